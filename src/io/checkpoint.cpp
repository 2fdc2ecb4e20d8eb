// Checkpoints in HDF5 (layout in checkpoint.h). Deterministic bytes: objects without timestamps,
// the file format pinned to the 1.8 feature set (superblock v2, object header v2, both
// checksummed), contiguous datasets written whole, objects created in a fixed order. The file is
// built in memory (core driver) and written by us, so disk errors are ours to report.
#include "io/checkpoint.h"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "io/output_dir.h"
#include "moldfill/version.h"

namespace moldfill::io {

namespace fs = std::filesystem;

namespace {

/// An HDF5 identifier closed by its own close function.
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void silence_hdf5() {
  // HDF5 prints its error stack to stderr by default; our exceptions say what went wrong.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::uint64_t fnv1a(const void* data, std::size_t n) {
  std::uint64_t h = 14695981039346656037ull;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

template <class T>
struct H5Types;
template <>
struct H5Types<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct H5Types<int> {
  static hid_t mem() { return H5T_NATIVE_INT; }
  static hid_t file() { return H5T_STD_I32LE; }
};
template <>
struct H5Types<long> {
  static hid_t mem() { return H5T_NATIVE_LONG; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <>
struct H5Types<char> {
  static hid_t mem() { return H5T_NATIVE_UCHAR; }
  static hid_t file() { return H5T_STD_U8LE; }
};
template <>
struct H5Types<std::uint64_t> {
  static hid_t mem() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
};

// ---- writing -----------------------------------------------------------------------------------

class Writer {
 public:
  void check(herr_t r, const std::string& op) const {
    if (r < 0) fail(op);
  }
  [[noreturn]] void fail(const std::string& op) const { throw std::runtime_error(op + " failed"); }

  hid_t group(hid_t parent, const char* name) {
    Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
    check(H5Pset_obj_track_times(gcpl, 0), "group property list");
    const hid_t g = H5Gcreate2(parent, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
    if (g < 0) fail(std::string("creating group ") + name);
    return g;
  }

  template <class T>
  void attribute(hid_t obj, const char* name, T value) {
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    Hid a(H5Acreate2(obj, name, H5Types<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) fail(std::string("creating attribute ") + name);
    check(H5Awrite(a, H5Types<T>::mem(), &value), std::string("writing attribute ") + name);
  }

  void string_attribute(hid_t obj, const char* name, const std::string& value) {
    Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
    check(H5Tset_size(type, value.size() + 1), "string type");
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    Hid a(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) fail(std::string("creating attribute ") + name);
    check(H5Awrite(a, type, value.c_str()), std::string("writing attribute ") + name);
  }

  /// A dataset of n_rows × n_cols (n_cols 1: 1-D) with its checksum attribute.
  template <class T>
  void dataset(hid_t parent, const char* name, const T* data, std::size_t n_rows, std::size_t n_cols = 1) {
    const hsize_t dims[2] = {n_rows, n_cols};
    Hid space(H5Screate_simple(n_cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
    write_dataset(parent, name, H5Types<T>::file(), H5Types<T>::mem(), space, data,
                  n_rows * n_cols * sizeof(T));
  }
  template <class T>
  void dataset(hid_t parent, const char* name, const std::vector<T>& v) {
    dataset(parent, name, v.data(), v.size());
  }

  void string_dataset(hid_t parent, const char* name, const std::string& text) {
    Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
    check(H5Tset_size(type, text.size() + 1), "string type");
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    write_dataset(parent, name, type, type, space, text.c_str(), text.size() + 1);
  }

 private:
  void write_dataset(hid_t parent, const char* name, hid_t file_type, hid_t mem_type, hid_t space,
                     const void* data, std::size_t n_bytes) {
    Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(H5Pset_obj_track_times(dcpl, 0), "dataset property list");
    // space allocated at creation and never filled: the bytes written are the data only
    check(H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY), "dataset allocation time");
    check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "dataset fill time");
    Hid d(H5Dcreate2(parent, name, file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
    if (!d.valid()) fail(std::string("creating dataset ") + name);
    if (n_bytes > 0)
      check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), std::string("writing ") + name);
    attribute<std::uint64_t>(d, "checksum", fnv1a(data, n_bytes));
  }
};

/// MOLDFILL_TEST_ABORT_AFTER_WRITE=checkpoint[:N]: abort between the write and the rename of the
/// N-th (default 1st) checkpoint this process writes.
void test_abort_hook() {
  static std::atomic<int> n_written{0};
  const int n = ++n_written;
  const char* env = std::getenv("MOLDFILL_TEST_ABORT_AFTER_WRITE");
  if (!env) return;
  const std::string v = env;
  if (v.rfind("checkpoint", 0) != 0) return;
  int target = 1;
  if (v.size() > 10 && v[10] == ':') target = std::atoi(v.c_str() + 11);
  if (n == target) std::abort();
}

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

template <class T>
std::vector<std::uint8_t> as_u8(const std::vector<T>& v) {
  std::vector<std::uint8_t> r(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) r[k] = static_cast<std::uint8_t>(v[k]);
  return r;
}

void write_state(Writer& w, hid_t file, const sim::State& s, const std::string& case_yaml, int threads) {
  w.attribute<int>(file, "format_version", checkpoint_format_version);
  w.attribute<double>(file, "t", s.t);
  w.attribute<int>(file, "step", s.step);
  w.attribute<int>(file, "threads", threads);
  w.string_attribute(file, "moldfill_version",
                     std::string(moldfill::version) + " (" + moldfill::git_commit + ")");
  w.string_dataset(file, "case", case_yaml);
  w.dataset(file, "phi", s.phi);
  w.dataset(file, "wetted", s.wetted);
  {
    Hid g(w.group(file, "flow"), H5Gclose);
    w.dataset(g, "velocity", s.flow.velocity);
    w.dataset(g, "pressure", s.flow.pressure);
  }
  {
    const auto& P = s.particles;
    Hid g(w.group(file, "particles"), H5Gclose);
    w.dataset(g, "id", P.id);
    w.dataset(g, "set", P.set);
    w.dataset(g, "x", P.x);
    w.dataset(g, "y", P.y);
    w.dataset(g, "radius", P.radius);
    w.dataset(g, "theta", P.theta);
    w.dataset(g, "u", P.u);
    w.dataset(g, "v", P.v);
    w.dataset(g, "omega", P.omega);
    w.dataset(g, "u_prev", P.u_prev);
    w.dataset(g, "v_prev", P.v_prev);
    w.dataset(g, "omega_prev", P.omega_prev);
    w.dataset(g, "has_history", P.has_history);
    std::vector<char> motion(P.motion.size());
    for (std::size_t k = 0; k < motion.size(); ++k) motion[k] = P.motion[k] == particles::Motion::prescribed;
    w.dataset(g, "motion", motion);
    w.dataset(g, "n_points", P.n_points);
    w.dataset(g, "fx", P.fx);
    w.dataset(g, "fy", P.fy);
    w.dataset(g, "torque", P.torque);
  }
  {
    Hid g(w.group(file, "front"), H5Gclose);
    w.attribute(g, "fluid_volume", s.front.fluid_volume);
    w.attribute(g, "front_x_center", s.front.front_x_center);
    w.attribute(g, "front_x_wall", s.front.front_x_wall);
    w.attribute(g, "phi_min", s.front.phi_min);
    w.attribute(g, "phi_max", s.front.phi_max);
  }
  {
    Hid g(w.group(file, "scalars"), H5Gclose);
    w.attribute(g, "fluid_lost", s.fluid_lost);
    w.attribute(g, "initial_volume", s.initial_volume);
  }
  if (!s.theta.empty()) {  // thermal runs only: isothermal checkpoints are as before
    Hid g(w.group(file, "thermal"), H5Gclose);
    w.dataset(g, "theta", s.theta);
    w.attribute(g, "initial_energy", s.initial_energy);
    w.attribute(g, "advected", s.energy.advected);
    w.attribute(g, "diffused", s.energy.diffused);
    w.attribute(g, "heating", s.energy.heating);
    w.attribute(g, "capacity", s.energy.capacity);
    const char* names[4] = {"diffused_bottom", "diffused_right", "diffused_top", "diffused_left"};
    for (int k = 0; k < 4; ++k) w.attribute(g, names[k], s.energy.diffused_side[k]);
  }
  {
    Hid g(w.group(file, "injection"), H5Gclose);
    w.attribute(g, "next_id", s.injection.next_id);
    w.attribute(g, "n_sets", s.injection.n_sets);
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os << s.injection.rng;
    w.string_dataset(g, "rng", os.str());
    w.dataset(g, "pattern", s.injection.pattern.empty() ? nullptr : s.injection.pattern.front().data(),
              s.injection.pattern.size(), 2);
  }
  {
    const auto& T = s.totals;
    Hid g(w.group(file, "totals"), H5Gclose);
    w.attribute(g, "picard_total", T.picard_total);
    w.attribute(g, "picard_max", T.picard_max);
    w.attribute(g, "factorizations", T.factorizations);
    w.attribute(g, "analyses", T.analyses);
    w.attribute(g, "max_concentration_substeps", T.max_concentration_substeps);
    w.attribute(g, "skipped_injections", T.skipped_injections);
    w.attribute(g, "particles_removed", T.particles_removed);
    w.attribute(g, "dropped_points_max", T.dropped_points_max);
    w.attribute(g, "worst_overlap", T.worst_overlap);
    w.attribute(g, "worst_penetration", T.worst_penetration);
    w.attribute(g, "phi_min", T.phi_min);
    w.attribute(g, "phi_max", T.phi_max);
  }
}

// ---- reading -----------------------------------------------------------------------------------

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("checkpoint '" + path_ + "': " + what);
  }

  hid_t open_object(hid_t parent, const std::string& where, const char* name) const {
    if (H5Lexists(parent, name, H5P_DEFAULT) <= 0)
      fail(where + name + " is missing (truncated or corrupted?)");
    const hid_t o = H5Oopen(parent, name, H5P_DEFAULT);
    if (o < 0) fail(where + name + " cannot be read (corrupted?)");
    return o;
  }

  template <class T>
  T attribute(hid_t obj, const std::string& where, const char* name) const {
    if (H5Aexists(obj, name) <= 0) fail("attribute " + where + name + " is missing");
    Hid a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    T value{};
    if (!a.valid() || H5Aread(a, H5Types<T>::mem(), &value) < 0)
      fail("attribute " + where + name + " cannot be read (corrupted?)");
    return value;
  }

  std::string string_attribute(hid_t obj, const std::string& where, const char* name) const {
    if (H5Aexists(obj, name) <= 0) fail("attribute " + where + name + " is missing");
    Hid a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) fail("attribute " + where + name + " cannot be read (corrupted?)");
    Hid type(H5Aget_type(a), H5Tclose);
    if (!type.valid() || H5Tget_class(type) != H5T_STRING)
      fail("attribute " + where + name + " is not a string");
    std::string buf(H5Tget_size(type), '\0');
    if (H5Aread(a, type, buf.data()) < 0) fail("attribute " + where + name + " cannot be read (corrupted?)");
    return buf.c_str();
  }

  /// A dataset of n_cols columns (1: 1-D), checked against its checksum.
  template <class T>
  std::vector<T> dataset(hid_t parent, const std::string& where, const char* name,
                         std::size_t n_cols = 1) const {
    Hid d(open_object(parent, where, name), H5Oclose);
    Hid space(H5Dget_space(d), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 0};
    if (rank != (n_cols == 1 ? 1 : 2) || H5Sget_simple_extent_dims(space, dims, nullptr) < 0 ||
        (n_cols > 1 && dims[1] != n_cols))
      fail("dataset " + where + name + " has the wrong shape");
    std::vector<T> v(dims[0] * (n_cols > 1 ? n_cols : 1));
    if (!v.empty() && H5Dread(d, H5Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      fail("dataset " + where + name + " cannot be read (truncated or corrupted?)");
    verify(d, where, name, v.data(), v.size() * sizeof(T));
    return v;
  }

  std::string string_dataset(hid_t parent, const std::string& where, const char* name) const {
    Hid d(open_object(parent, where, name), H5Oclose);
    Hid type(H5Dget_type(d), H5Tclose);
    if (!type.valid() || H5Tget_class(type) != H5T_STRING)
      fail("dataset " + where + name + " is not a string");
    std::string buf(H5Tget_size(type), '\0');
    if (H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      fail("dataset " + where + name + " cannot be read (truncated or corrupted?)");
    verify(d, where, name, buf.data(), buf.size());
    return buf.c_str();
  }

 private:
  void verify(hid_t d, const std::string& where, const char* name, const void* data, std::size_t n) const {
    if (attribute<std::uint64_t>(d, where + name + "/", "checksum") != fnv1a(data, n))
      fail("dataset " + where + name + " fails its checksum (corrupted)");
  }
  std::string path_;
};

template <class T>
void require_size(const Reader& r, const std::vector<T>& v, std::size_t n, const char* name) {
  if (v.size() != n)
    r.fail(std::string("dataset ") + name + " holds " + std::to_string(v.size()) + " values, expected " +
           std::to_string(n));
}

}  // namespace

// Jenkins lookup3, HDF5's metadata checksum: internal (H5private.h) but exported by libhdf5.
extern "C" std::uint32_t H5_checksum_metadata(const void* data, std::size_t len, std::uint32_t initval);

namespace {

/// H5Fget_file_image (1.10.8) clears the "open for writing" status flags in its copy of a v2
/// superblock but keeps the checksum computed with them set: recompute it, over the 44 bytes
/// before it as HDF5 does. The image then equals, byte for byte, the file HDF5 writes at close.
void fix_superblock_checksum(std::string& image) {
  const auto* b = reinterpret_cast<const unsigned char*>(image.data());
  if (image.size() < 48 || std::memcmp(b, "\x89HDF\r\n\x1a\n", 8) != 0 || b[8] != 2 || b[9] != 8 ||
      b[10] != 8)
    throw std::runtime_error("unexpected superblock in the HDF5 file image");
  const std::uint32_t c = H5_checksum_metadata(image.data(), 44, 0);
  for (int k = 0; k < 4; ++k) image[44 + k] = static_cast<char>((c >> (8 * k)) & 0xff);
}

/// The checkpoint as the bytes of an HDF5 file built in memory (core driver, no backing store):
/// HDF5 never meets the disk, so a full or failing disk is met by write_bytes below (HDF5 1.10
/// crashes at exit after a file whose close failed on a write error).
std::string checkpoint_image(const sim::State& s, const std::string& case_yaml, int threads) {
  static std::atomic<int> n_images{0};
  Writer w;
  Hid fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  w.check(H5Pset_obj_track_times(fcpl, 0), "file creation property list");  // the root group
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  w.check(H5Pset_fapl_core(fapl, 1 << 20, 0), "in-memory file driver");
  w.check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), "file format bounds");
  const std::string name = "moldfill-checkpoint-image-" + std::to_string(++n_images);
  Hid file(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose);
  if (!file.valid()) w.fail("creating the HDF5 file in memory");
  write_state(w, file, s, case_yaml, threads);
  w.check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flushing");
  const ssize_t n = H5Fget_file_image(file, nullptr, 0);
  if (n <= 0) w.fail("taking the file image");
  std::string image(static_cast<std::size_t>(n), '\0');
  if (H5Fget_file_image(file, image.data(), image.size()) != n) w.fail("taking the file image");
  fix_superblock_checksum(image);
  return image;
}

/// Writes bytes to path and fsyncs it; throws with errno's message (ENOSPC, EDQUOT, EFBIG, ...).
void write_bytes(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(std::string("cannot create it: ") + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      const int err = k < 0 ? errno : ENOSPC;
      ::close(fd);
      throw std::runtime_error(std::string("write failed: ") + std::strerror(err));
    }
    done += static_cast<std::size_t>(k);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(std::string("fsync failed: ") + std::strerror(err));
  }
  if (::close(fd) != 0) throw std::runtime_error(std::string("close failed: ") + std::strerror(errno));
}

}  // namespace

void write_checkpoint(const std::string& path, const sim::State& s, const std::string& resolved_case_yaml,
                      int threads) {
  silence_hdf5();
  record_output(path);
  const std::string tmp = path + ".tmp";
  std::string image;
  try {
    image = checkpoint_image(s, resolved_case_yaml, threads);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot build checkpoint '" + path + "' (step " + std::to_string(s.step) +
                             "): " + e.what());
  }
  try {
    write_bytes(tmp, image);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    char t[32];
    std::snprintf(t, sizeof t, "%.10g", s.t);
    throw std::runtime_error("cannot write checkpoint '" + tmp + "' (step " + std::to_string(s.step) +
                             ", t = " + t + "): " + e.what());
  }
  test_abort_hook();
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  const fs::path parent = fs::path(path).parent_path();
  fsync_path(parent.empty() ? "." : parent.string(), true);
}

CheckpointData read_checkpoint(const std::string& path) {
  silence_hdf5();
  if (!fs::exists(path)) throw std::runtime_error("checkpoint '" + path + "' does not exist");
  if (!fs::is_regular_file(path)) throw std::runtime_error("checkpoint '" + path + "' is not a file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw std::runtime_error("checkpoint '" + path + "' is not an HDF5 file (truncated or corrupted?)");
  Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid())
    throw std::runtime_error("checkpoint '" + path + "' cannot be opened as HDF5 (truncated or corrupted?)");
  Reader r(path);
  CheckpointData d;
  d.format_version = r.attribute<int>(file, "/", "format_version");
  d.moldfill_version = r.string_attribute(file, "/", "moldfill_version");
  if (d.format_version != checkpoint_format_version)
    r.fail("format version " + std::to_string(d.format_version) + " (written by moldfill " +
           d.moldfill_version + "); this moldfill (" + moldfill::version + " (" + moldfill::git_commit +
           ")) reads format version " + std::to_string(checkpoint_format_version) + " only");
  auto& s = d.state;
  s.t = r.attribute<double>(file, "/", "t");
  s.step = r.attribute<int>(file, "/", "step");
  d.threads = r.attribute<int>(file, "/", "threads");
  d.case_yaml = r.string_dataset(file, "/", "case");
  s.phi = r.dataset<double>(file, "/", "phi");
  s.wetted = r.dataset<char>(file, "/", "wetted");
  {
    Hid g(r.open_object(file, "/", "flow"), H5Oclose);
    s.flow.velocity = r.dataset<double>(g, "/flow/", "velocity");
    s.flow.pressure = r.dataset<double>(g, "/flow/", "pressure");
  }
  {
    auto& P = s.particles;
    Hid g(r.open_object(file, "/", "particles"), H5Oclose);
    const std::string at = "/particles/";
    P.id = r.dataset<int>(g, at, "id");
    const std::size_t n = P.id.size();
    auto ints = [&](std::vector<int>& v, const char* name) {
      v = r.dataset<int>(g, at, name);
      require_size(r, v, n, name);
    };
    auto doubles = [&](std::vector<double>& v, const char* name) {
      v = r.dataset<double>(g, at, name);
      require_size(r, v, n, name);
    };
    ints(P.set, "set");
    doubles(P.x, "x");
    doubles(P.y, "y");
    doubles(P.radius, "radius");
    doubles(P.theta, "theta");
    doubles(P.u, "u");
    doubles(P.v, "v");
    doubles(P.omega, "omega");
    doubles(P.u_prev, "u_prev");
    doubles(P.v_prev, "v_prev");
    doubles(P.omega_prev, "omega_prev");
    P.has_history = r.dataset<char>(g, at, "has_history");
    require_size(r, P.has_history, n, "has_history");
    const auto motion = r.dataset<char>(g, at, "motion");
    require_size(r, motion, n, "motion");
    P.motion.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      P.motion[k] = motion[k] ? particles::Motion::prescribed : particles::Motion::free;
    ints(P.n_points, "n_points");
    doubles(P.fx, "fx");
    doubles(P.fy, "fy");
    doubles(P.torque, "torque");
  }
  {
    Hid g(r.open_object(file, "/", "front"), H5Oclose);
    const std::string at = "/front/";
    s.front.fluid_volume = r.attribute<double>(g, at, "fluid_volume");
    s.front.front_x_center = r.attribute<double>(g, at, "front_x_center");
    s.front.front_x_wall = r.attribute<double>(g, at, "front_x_wall");
    s.front.phi_min = r.attribute<double>(g, at, "phi_min");
    s.front.phi_max = r.attribute<double>(g, at, "phi_max");
  }
  {
    Hid g(r.open_object(file, "/", "scalars"), H5Oclose);
    s.fluid_lost = r.attribute<double>(g, "/scalars/", "fluid_lost");
    s.initial_volume = r.attribute<double>(g, "/scalars/", "initial_volume");
  }
  if (H5Lexists(file, "thermal", H5P_DEFAULT) > 0) {
    Hid g(r.open_object(file, "/", "thermal"), H5Oclose);
    const std::string at = "/thermal/";
    s.theta = r.dataset<double>(g, at, "theta");
    require_size(r, s.theta, s.phi.empty() ? s.theta.size() : s.phi.size(), "theta");
    s.initial_energy = r.attribute<double>(g, at, "initial_energy");
    s.energy.advected = r.attribute<double>(g, at, "advected");
    s.energy.diffused = r.attribute<double>(g, at, "diffused");
    s.energy.heating = r.attribute<double>(g, at, "heating");
    s.energy.capacity = r.attribute<double>(g, at, "capacity");
    const char* names[4] = {"diffused_bottom", "diffused_right", "diffused_top", "diffused_left"};
    for (int k = 0; k < 4; ++k) s.energy.diffused_side[k] = r.attribute<double>(g, at, names[k]);
  }
  {
    Hid g(r.open_object(file, "/", "injection"), H5Oclose);
    const std::string at = "/injection/";
    s.injection.next_id = r.attribute<int>(g, at, "next_id");
    s.injection.n_sets = r.attribute<int>(g, at, "n_sets");
    std::istringstream is(r.string_dataset(g, at, "rng"));
    is.imbue(std::locale::classic());
    is >> s.injection.rng;
    if (is.fail()) r.fail("dataset /injection/rng is not a std::mt19937_64 state");
    const auto flat = r.dataset<double>(g, at, "pattern", 2);
    s.injection.pattern.resize(flat.size() / 2);
    for (std::size_t k = 0; k < s.injection.pattern.size(); ++k)
      s.injection.pattern[k] = {flat[2 * k], flat[2 * k + 1]};
  }
  {
    auto& T = s.totals;
    Hid g(r.open_object(file, "/", "totals"), H5Oclose);
    const std::string at = "/totals/";
    T.picard_total = r.attribute<long>(g, at, "picard_total");
    T.picard_max = r.attribute<int>(g, at, "picard_max");
    T.factorizations = r.attribute<int>(g, at, "factorizations");
    T.analyses = r.attribute<int>(g, at, "analyses");
    T.max_concentration_substeps = r.attribute<int>(g, at, "max_concentration_substeps");
    T.skipped_injections = r.attribute<long>(g, at, "skipped_injections");
    T.particles_removed = r.attribute<int>(g, at, "particles_removed");
    T.dropped_points_max = r.attribute<int>(g, at, "dropped_points_max");
    T.worst_overlap = r.attribute<double>(g, at, "worst_overlap");
    T.worst_penetration = r.attribute<double>(g, at, "worst_penetration");
    T.phi_min = r.attribute<double>(g, at, "phi_min");
    T.phi_max = r.attribute<double>(g, at, "phi_max");
  }
  if (s.phi.size() % 4 != 0)
    r.fail("dataset /phi holds " + std::to_string(s.phi.size()) + " values, not 4 per element");
  if (s.flow.pressure.size() % 3 != 0 || s.flow.velocity.size() % 2 != 0)
    r.fail("datasets /flow/velocity and /flow/pressure do not hold 2 per node and 3 per element");
  return d;
}

std::string checkpoint_file_name(int step) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "checkpoint_%06d.h5", step);
  return buf;
}

std::vector<CheckpointFile> list_checkpoints(const std::string& dir) {
  std::vector<CheckpointFile> r;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return r;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    // checkpoint_<digits>.h5 (not std::regex: GCC 12 warns falsely inside it)
    const std::string file = entry.path().filename().string();
    constexpr std::string_view prefix = "checkpoint_", suffix = ".h5";
    if (!entry.is_regular_file() || file.size() <= prefix.size() + suffix.size() ||
        !file.starts_with(prefix) || !file.ends_with(suffix))
      continue;
    const std::string digits = file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    r.push_back({std::stoi(digits), entry.path().string()});
  }
  std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
  return r;
}

std::string resolve_checkpoint_path(const std::string& arg) {
  fs::path p(arg);
  if (fs::is_regular_file(p)) return arg;
  if (!fs::exists(p) && p.filename() == "latest") p = p.parent_path();
  if (fs::is_directory(p)) {
    const fs::path dir = fs::is_directory(p / "checkpoints") ? p / "checkpoints" : p;
    const auto list = list_checkpoints(dir.string());
    if (list.empty())
      throw std::invalid_argument("--restart " + arg + ": no checkpoint files (checkpoint_<step>.h5) in '" +
                                  dir.string() + "'");
    return list.back().path;
  }
  throw std::invalid_argument("--restart " + arg +
                              ": no such checkpoint file or directory (give a checkpoint_<step>.h5, the "
                              "run's directory, or <dir>/latest)");
}

CheckpointWriter::CheckpointWriter(std::string outdir, std::string resolved_case_yaml, int threads, int keep)
    : dir_((fs::path(outdir) / "checkpoints").string()),
      case_yaml_(std::move(resolved_case_yaml)),
      threads_(threads),
      keep_(std::max(1, keep)) {}

void CheckpointWriter::on_checkpoint(const sim::State& s) {
  fs::create_directories(dir_);
  const std::string path = (fs::path(dir_) / checkpoint_file_name(s.step)).string();
  write_checkpoint(path, s, case_yaml_, threads_);
  last_path_ = path;
  // keep the newest keep_ at or before this step; later ones belong to a continuation this run redoes
  auto list = list_checkpoints(dir_);
  int kept = 0;
  for (auto it = list.rbegin(); it != list.rend(); ++it) {
    if (it->step <= s.step && kept < keep_) {
      ++kept;
      continue;
    }
    std::error_code ec;
    fs::remove(it->path, ec);
  }
}

}  // namespace moldfill::io
