#include "io/output_dir.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace moldfill::io {

namespace fs = std::filesystem;

namespace {

bool digits_between(const std::string& s, std::string_view prefix, std::string_view suffix) {
  if (s.size() <= prefix.size() + suffix.size() || !s.starts_with(prefix) || !s.ends_with(suffix))
    return false;
  const std::string d = s.substr(prefix.size(), s.size() - prefix.size() - suffix.size());
  return d.find_first_not_of("0123456789") == std::string::npos;
}

/// The folders of outputs (scanned one level deep).
constexpr const char* output_folders[] = {"fields", "particles", "figures", "checkpoints"};

/// rel without a trailing ".tmp" (a write torn by a kill belongs to the file it was to become).
std::string without_tmp(const std::string& rel) {
  return rel.ends_with(".tmp") ? rel.substr(0, rel.size() - 4) : rel;
}

std::string manifest_header() {
  return "# files written by moldfill in this directory, relative to it (only these are ever removed "
         "or replaced by a later run)\n";
}

std::set<std::string> read_manifest(const fs::path& dir) {
  std::set<std::string> r;
  std::ifstream in(dir / manifest_file_name);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    // never anything outside the directory, whatever the file says
    const fs::path p(line);
    if (p.is_absolute() || std::any_of(p.begin(), p.end(), [](const fs::path& c) { return c == ".."; }))
      continue;
    r.insert(line);
  }
  return r;
}

void write_manifest_fresh(const fs::path& dir) {
  const fs::path p = dir / manifest_file_name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << manifest_header();
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + p.string() + "': " + std::strerror(errno));
}

/// The entries of dir and of its output folders that are not themselves folders, relative to dir.
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> r;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool folder =
        std::find(std::begin(output_folders), std::end(output_folders), name) != std::end(output_folders);
    if (folder && e.is_directory() && !e.is_symlink()) {
      std::error_code ec2;
      for (const auto& f : fs::directory_iterator(e.path(), ec2))
        r.push_back(name + "/" + f.path().filename().string());
    } else {
      r.push_back(name);
    }
  }
  std::sort(r.begin(), r.end());
  return r;
}

// --- the active manifests -------------------------------------------------------------------

struct Active {
  std::set<std::string> entries;
  int users = 0;
  bool start = false;  // the manifest is started at the first file (the directory may not exist yet)
};
std::mutex active_mutex;
std::map<std::string, Active>& active() {
  static std::map<std::string, Active> m;
  return m;
}
std::string key_of(const std::string& dir) { return fs::absolute(dir).lexically_normal().string(); }

// --- the locks: closed in forked children (the solver's worker), which must neither release
// the run's lock (flock: only the last close of the open file does) nor keep it after the run
std::mutex lock_mutex;
std::vector<int>& held_locks() {
  static std::vector<int> v;
  return v;
}
extern "C" void close_locks_in_child() {
  for (int fd : held_locks()) ::close(fd);
  held_locks().clear();
}

/// The pid written in a lock file, or 0.
long holder_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  return n > 0 ? std::strtol(buf, nullptr, 10) : 0;
}

}  // namespace

bool is_output_name(const std::string& rel_in) {
  const std::string rel = without_tmp(rel_in);
  static const std::set<std::string> fixed = {"case.yaml",
                                              "summary.json",
                                              "log.csv",
                                              "probes.csv",
                                              "front.csv",
                                              "particles.csv",
                                              "particles.csv.gz",  // docs/runs/ensembles/keep.sh
                                              "fields.pvd",
                                              "particles.pvd",
                                              "analysis.json",
                                              "wall_arrivals.csv",
                                              "frozen.csv",
                                              "wall_contacts.csv",
                                              manifest_file_name,
                                              lock_file_name,
                                              "figures/front_contours.csv",
                                              "figures/front_contours.csv.gz",
                                              "figures/last_state.bin",
                                              "figures/particles_by_set.png",
                                              "figures/trajectories_set1.png",
                                              "figures/shear_rate.png",
                                              "figures/front.png",
                                              "figures/compare_trajectories_set1.png",
                                              "figures/compare_front.png",
                                              "figures/analysis_near_front.png",
                                              "figures/analysis_wall_order.png",
                                              "figures/analysis_profiles.png",
                                              "figures/analysis_wall_arrivals.png",
                                              "figures/analysis_wall_contacts.png",
                                              "figures/analysis_shear.png"};
  if (fixed.count(rel)) return true;
  return digits_between(rel, "fields/fields_", ".vtu") ||
         digits_between(rel, "particles/particles_", ".vtp") ||
         digits_between(rel, "checkpoints/checkpoint_", ".h5");
}

bool has_manifest(const std::string& dir) { return fs::exists(fs::path(dir) / manifest_file_name); }

namespace {
/// summary.json or log.csv: the files that mark a run of before the manifests.
bool has_run_files(const fs::path& d) {
  std::error_code ec;
  return fs::exists(d / "summary.json", ec) || fs::exists(d / "log.csv", ec);
}

/// fs::create_directories, its failure said with the part of the path that stops it (a file where
/// a directory should be) instead of the library's "filesystem error: ...".
void create_output_directories(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!ec) return;
  for (fs::path p = fs::path(dir).parent_path(); !p.empty(); p = p.parent_path()) {
    std::error_code sec;
    const fs::file_status st = fs::status(p, sec);
    if (!sec && fs::exists(st) && !fs::is_directory(st))
      throw std::invalid_argument("cannot create the output directory '" + dir + "': '" + p.string() +
                                  "' is a file, not a directory");
    if (p == p.parent_path()) break;
  }
  throw std::runtime_error("cannot create the output directory '" + dir + "': " + ec.message());
}
}  // namespace

bool holds_run(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  return has_run_files(d) || fs::exists(d / manifest_file_name, ec) || fs::exists(d / lock_file_name, ec) ||
         (fs::is_directory(d / "checkpoints", ec) && !fs::is_empty(d / "checkpoints", ec));
}

OutputDirLock::OutputDirLock(const std::string& dir, bool shared) {
  static std::once_flag once;
  std::call_once(once, [] { pthread_atfork(nullptr, nullptr, close_locks_in_child); });
  const fs::path d(dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw std::invalid_argument("output directory '" + dir + "' exists and is not a directory");
  if (!shared) create_output_directories(dir);
  const std::string path = (d / lock_file_name).string();
  // a reader creates the lock file only in a directory that holds a run (a run of before the lock
  // files, or a copy without its dot files), so that analyze of any other directory leaves it as it
  // was; a run makes the file before its first output and leaves it
  const bool reader_may_create = has_run_files(d) || has_manifest(dir);
  fd_ = shared && !reader_may_create ? ::open(path.c_str(), O_RDONLY | O_CLOEXEC)
                                     : ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0 && shared && reader_may_create)
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);  // read-only dir
  if (fd_ < 0) {
    if (shared) return;  // no lock file, or a directory the reader may not read it in: nothing to hold
    throw std::runtime_error("cannot create the lock file '" + path + "': " + std::strerror(errno));
  }
  // a holder that has just died (its pid gone) is being released by the kernel: wait a little
  const auto t0 = std::chrono::steady_clock::now();
  while (::flock(fd_, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EINTR) continue;
    const long pid = holder_pid(fd_);
    const bool gone = pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    if (err == EWOULDBLOCK && gone && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw std::runtime_error("cannot lock '" + path + "': " + std::strerror(err));
    throw std::invalid_argument("output directory '" + dir + "' is in use by another moldfill run (" +
                                (pid > 0 ? "pid " + std::to_string(pid) : std::string("pid unknown")) +
                                ", lock " + path +
                                "); wait for it to finish or choose another directory with -o");
  }
  if (!shared) {
    const std::string text = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 ||
        ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
      throw std::runtime_error("cannot write the lock file '" + path + "': " + std::strerror(errno));
  }
  std::lock_guard g(lock_mutex);
  held_locks().push_back(fd_);
}

OutputDirLock::~OutputDirLock() {
  if (fd_ < 0) return;
  {
    std::lock_guard g(lock_mutex);
    auto& v = held_locks();
    v.erase(std::remove(v.begin(), v.end(), fd_), v.end());
  }
  ::close(fd_);
}

void prepare_output_dir(const std::string& outdir, bool overwrite) {
  const fs::path dir(outdir);
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw std::invalid_argument("output directory '" + outdir + "' exists and is not a directory");
  create_output_directories(outdir);
  const bool manifest = has_manifest(outdir);
  const bool legacy = !manifest && has_run_files(dir);
  const std::set<std::string> listed = manifest ? read_manifest(dir) : std::set<std::string>{};
  // a manifest holds a run once a file it lists exists (not one killed before its first output)
  const auto listed_existing = std::find_if(listed.begin(), listed.end(),
                                            [&](const std::string& rel) { return fs::exists(dir / rel); });
  const bool listed_exist = listed_existing != listed.end();
  if ((listed_exist || legacy) && !overwrite) {
    // the file that says so: one the manifest lists, or the summary.json / log.csv of an older run
    const std::string found = listed_exist ? std::string(manifest_file_name) + " lists " + *listed_existing
                              : fs::exists(dir / "summary.json") ? std::string("summary.json")
                                                                 : std::string("log.csv");
    throw std::invalid_argument("output directory '" + outdir + "' holds a previous run (" + found +
                                "); use --overwrite to replace it or choose another directory with -o");
  }
  std::vector<std::string> ours, foreign;
  for (const auto& rel : files_in(dir)) {
    if (rel == manifest_file_name || rel == lock_file_name) continue;
    const bool in_manifest = listed.count(rel) || listed.count(without_tmp(rel));
    if (in_manifest || (legacy && is_output_name(rel)))
      ours.push_back(rel);
    else if (is_output_name(rel))
      foreign.push_back(rel);
  }
  if (!foreign.empty()) {
    std::string more;
    if (foreign.size() > 1) {
      more = " (and";
      for (std::size_t k = 1; k < foreign.size() && k < 4; ++k) more += " " + foreign[k];
      more += foreign.size() > 4 ? " ...)" : ")";
    }
    throw std::invalid_argument(
        "output directory '" + outdir + "' holds '" + (dir / foreign[0]).string() + "'" + more +
        ", not written by moldfill (not in " + (dir / manifest_file_name).string() +
        "): a run would replace it; move it away or choose another directory with -o (nothing was removed)");
  }
  if (overwrite) {
    for (const auto& rel : ours) {
      std::error_code ec;
      if (fs::is_directory(fs::symlink_status(dir / rel))) continue;  // only files are ever listed
      fs::remove(dir / rel, ec);
      if (ec) throw std::runtime_error("cannot remove '" + (dir / rel).string() + "': " + ec.message());
    }
    for (const char* folder : output_folders) {
      std::error_code ec;
      if (fs::is_directory(fs::symlink_status(dir / folder)) && fs::is_empty(dir / folder, ec))
        fs::remove(dir / folder, ec);
    }
  }
  write_manifest_fresh(dir);
}

ManifestScope::ManifestScope(const std::string& dir, bool create) : dir_(key_of(dir)) {
  const fs::path d(dir);
  const bool start = !has_manifest(dir);
  if (start) {
    const bool legacy = has_run_files(d);
    if (!create || legacy) return;
  }
  std::lock_guard g(active_mutex);
  Active& a = active()[dir_];
  if (a.users++ == 0) {
    a.entries = start ? std::set<std::string>{} : read_manifest(d);
    a.start = start;
  }
  active_ = true;
}

ManifestScope::~ManifestScope() {
  if (!active_) return;
  std::lock_guard g(active_mutex);
  auto it = active().find(dir_);
  if (it != active().end() && --it->second.users == 0) active().erase(it);
}

void record_output(const std::string& path) {
  std::lock_guard g(active_mutex);
  if (active().empty()) return;
  const fs::path p = fs::absolute(path).lexically_normal();
  for (auto& [dir, a] : active()) {
    const fs::path rel = p.lexically_relative(dir);
    if (rel.empty() || *rel.begin() == ".." || rel == ".") continue;
    const std::string r = rel.generic_string();
    if (a.entries.count(r)) return;
    std::error_code ec;
    if (fs::exists(fs::symlink_status(p, ec)))
      throw std::runtime_error("refusing to replace '" + p.string() + "': not written by moldfill (not in " +
                               (fs::path(dir) / manifest_file_name).string() + ")");
    if (a.start) {
      fs::create_directories(dir);
      write_manifest_fresh(dir);
      a.start = false;
    }
    const fs::path mp = fs::path(dir) / manifest_file_name;
    std::ofstream out(mp, std::ios::binary | std::ios::app);
    out << r << '\n';
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + mp.string() + "': " + std::strerror(errno));
    a.entries.insert(r);
    return;
  }
}

}  // namespace moldfill::io
