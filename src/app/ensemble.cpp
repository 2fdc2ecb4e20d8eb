#include "app/ensemble.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "app/run.h"
#include "io/case_file.h"
#include "io/vtk.h"
#include "moldfill/version.h"

namespace moldfill::app {

namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t kStreamOffset = 1ULL << 62;  // draws between the two streams

/// Writes text to p unless p holds exactly that already; true when written.
bool write_if_changed(const fs::path& p, const std::string& text) {
  std::error_code ec;
  if (fs::is_regular_file(p, ec) && io::read_file(p.string()) == text) return false;
  io::write_file_atomically(p.string(), text);
  return true;
}

std::string this_program() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("moldfill") : exe.string();
}

const char* const kEnsembleFile = "ensemble.yaml";

std::string snakefile_text(const std::string& binary) {
  // Snakemake 7.x. The job's output is summary.json alone: the run writes it when it finishes, so
  // a seed without it is unfinished and a directory output (deleted before a rerun, checkpoints
  // with it) is avoided. Paths are relative to this file's directory (workdir).
  return fmt::format(R"PY(# Written by `moldfill ensemble` (moldfill {version}).
# One job per case file cases/seed-XXXX.yaml: `moldfill run` into seed-XXXX/, log in logs/seed-XXXX.log.
#   here:   snakemake -s DIR/Snakefile --cores 2
#   Slurm:  snakemake -s DIR/Snakefile --slurm --jobs 10 \
#             --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION runtime=1440 mem_mb=4000
# A job's only output is the run's summary.json, written when the run has finished: a finished seed
# is never rerun (unless its case file changes), and an unfinished one continues from its latest
# checkpoint (seed-XXXX/checkpoints/) when there is one. --set-threads seed=N gives each run N
# threads (default 2, at most --cores); --config moldfill=PATH another moldfill program.

workdir: workflow.basedir

MOLDFILL = config.get("moldfill", "{binary}")
SEEDS = sorted(glob_wildcards("cases/seed-{{seed,[0-9]+}}.yaml").seed)


rule all:
    input:
        expand("seed-{{seed}}/summary.json", seed=SEEDS),


rule seed:
    input:
        "cases/seed-{{seed}}.yaml",
    output:
        "seed-{{seed}}/summary.json",
    log:
        "logs/seed-{{seed}}.log",
    threads: 2
    shell:
        """
        if ls seed-{{wildcards.seed}}/checkpoints/checkpoint_*.h5 > /dev/null 2>&1; then
          echo "== $(date -u '+%Y-%m-%d %H:%M:%S') seed {{wildcards.seed}}: continuing from seed-{{wildcards.seed}}/checkpoints/latest, {{threads}} threads" >> {{log:q}}
          "{{MOLDFILL}}" run {{input:q}} --restart seed-{{wildcards.seed}}/checkpoints/latest --threads {{threads}} >> {{log:q}} 2>&1
        else
          echo "== $(date -u '+%Y-%m-%d %H:%M:%S') seed {{wildcards.seed}}: starting, {{threads}} threads" >> {{log:q}}
          "{{MOLDFILL}}" run {{input:q}} -o seed-{{wildcards.seed}} --overwrite --threads {{threads}} >> {{log:q}} 2>&1
        fi
        """
)PY",
                     fmt::arg("version", moldfill::version), fmt::arg("binary", binary));
}

}  // namespace

std::string differing_keys(const std::string& a, const std::string& b, const std::vector<std::string>& ignore,
                           const std::string& in_a, const std::string& in_b) {
  const auto fa = io::flat_keys(a), fb = io::flat_keys(b);
  std::map<std::string, std::string> keys;
  for (const auto& [k, v] : fa) keys[k];
  for (const auto& [k, v] : fb) keys[k];
  std::string r;
  int n = 0;
  for (const auto& entry : keys) {
    const std::string& k = entry.first;  // a structured binding cannot be captured before C++20 (clang 14)
    if (std::any_of(ignore.begin(), ignore.end(), [&](const std::string& p) {
          return k.rfind(p, 0) == 0 && (k.size() == p.size() || k[p.size()] == '.' || k[p.size()] == '[');
        }))
      continue;
    const auto ia = fa.find(k), ib = fb.find(k);
    const std::string va = ia == fa.end() ? "absent" : ia->second;
    const std::string vb = ib == fb.end() ? "absent" : ib->second;
    if (va == vb) continue;
    if (n++ < 3) r += fmt::format("{}{} is {} {}, {} {}", r.empty() ? "" : "; ", k, va, in_a, vb, in_b);
  }
  if (n > 3) r += fmt::format(" (and {} more)", n - 3);
  return r;
}

std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint32_t member_seed(SeedStream s, std::uint64_t k) {
  const std::uint64_t i = k + (s == SeedStream::random ? kStreamOffset : 0);
  return static_cast<std::uint32_t>(splitmix64_mix(i * kGolden) >> 32);
}

std::string member_name(long k) { return fmt::format("seed-{:04d}", k); }

EnsembleWritten write_ensemble(const EnsembleOptions& opt) {
  if (opt.seeds < 1 || opt.seeds > kMaxSeed)
    throw std::invalid_argument(
        fmt::format("ensemble: --seeds must be an integer from 1 to {}, got {}", kMaxSeed, opt.seeds));
  if (opt.first_seed < 1 || opt.first_seed > kMaxSeed)
    throw std::invalid_argument(fmt::format("ensemble: --first-seed must be an integer from 1 to {}, got {}",
                                            kMaxSeed, opt.first_seed));
  if (opt.first_seed - 1 > kMaxSeed - opt.seeds)
    throw std::invalid_argument(
        fmt::format("ensemble: the last seed, --first-seed + --seeds - 1 = {}, is above {}",
                    opt.first_seed + opt.seeds - 1, kMaxSeed));
  if (opt.dir.empty()) throw std::invalid_argument("ensemble: -o DIR is required (the ensemble's directory)");
  for (const auto& s : opt.sets)
    for (const char* key : {"particles.injection.seed", "particles.random.seed"})
      if (s.rfind(key, 0) == 0 && s.size() > std::string(key).size() && s[std::string(key).size()] == '=')
        throw std::invalid_argument(fmt::format(
            "ensemble: --set {}: {} is drawn per seed by the ensemble (docs/method.md \"Ensembles\"); "
            "use --first-seed to choose which seeds",
            s, key));
  sim::Case c = io::load_case(opt.case_arg, opt.sets);
  if (!c.particles.injection && !c.particles.random)
    throw std::invalid_argument(
        "ensemble: case '" + opt.case_arg +
        "' has neither particles.injection nor particles.random: every seed would be the same run");

  // the case without its seeds (both 0) identifies the ensemble
  sim::Case base = c;
  if (base.particles.injection) base.particles.injection->seed = 0;
  if (base.particles.random) base.particles.random->seed = 0;
  const std::string base_yaml = io::dump_case(base);
  const fs::path dir(opt.dir);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument("ensemble: '" + opt.dir + "' exists and is not a directory");
  const fs::path ens_file = dir / kEnsembleFile;
  if (fs::exists(ens_file, ec)) {
    const std::string before = io::read_file(ens_file.string());
    std::string diff;
    try {
      diff = differing_keys(before, base_yaml);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("ensemble: '" + ens_file.string() + "' cannot be read: " + e.what());
    }
    if (!diff.empty())
      throw std::invalid_argument("ensemble: '" + opt.dir + "' holds an ensemble of another case (" + diff +
                                  "; the seeds aside); extend it with the same case and --set values, "
                                  "or choose another directory with -o");
  } else if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    throw std::invalid_argument("ensemble: '" + opt.dir + "' exists, is not empty and holds no " +
                                kEnsembleFile +
                                ": not an ensemble directory; choose another directory with -o");
  }
  fs::create_directories(dir / "cases");
  fs::create_directories(dir / "logs");
  write_if_changed(
      ens_file,
      "# the case of every seed of this ensemble, particles.injection.seed and particles.random.seed "
      "aside (0 here: cases/seed-XXXX.yaml hold them)\n" +
          base_yaml);

  EnsembleWritten out;
  for (long k = opt.first_seed; k < opt.first_seed + opt.seeds; ++k) {
    sim::Case m = c;
    std::string seeds;
    if (m.particles.injection) {
      m.particles.injection->seed = member_seed(SeedStream::injection, static_cast<std::uint64_t>(k));
      seeds += fmt::format("particles.injection.seed = draw {} of the injection stream", k);
    }
    if (m.particles.random) {
      m.particles.random->seed = member_seed(SeedStream::random, static_cast<std::uint64_t>(k));
      seeds +=
          fmt::format("{}particles.random.seed = draw {} of the random stream", seeds.empty() ? "" : ", ", k);
    }
    const std::string text =
        fmt::format("# {} of an ensemble (moldfill ensemble): {}\n", member_name(k), seeds) +
        io::dump_case(m);
    const fs::path p = dir / "cases" / (member_name(k) + ".yaml");
    (write_if_changed(p, text) ? out.written : out.unchanged).push_back(p.string());
  }
  const std::string binary = opt.moldfill_binary.empty() ? this_program() : opt.moldfill_binary;
  out.snakefile_written = write_if_changed(dir / "Snakefile", snakefile_text(binary));
  return out;
}

int ensemble_command(const EnsembleOptions& opt) {
  const EnsembleWritten w = write_ensemble(opt);
  std::printf("%s: seeds %s to %s, %zu case file%s written, %zu unchanged%s\n", opt.dir.c_str(),
              member_name(opt.first_seed).c_str(), member_name(opt.first_seed + opt.seeds - 1).c_str(),
              w.written.size(), w.written.size() == 1 ? "" : "s", w.unchanged.size(),
              w.snakefile_written ? ", Snakefile written" : "");
  const std::string snakefile = shell_quoted(opt.dir + "/Snakefile"), dir = shell_quoted(opt.dir);
  std::printf(
      "run the seeds here with\n  snakemake -s %s --cores 2\n"
      "or on a Slurm cluster with\n  snakemake -s %s --slurm --jobs 10 --default-resources "
      "slurm_account=ACCOUNT slurm_partition=PARTITION runtime=1440 mem_mb=4000\n"
      "then: moldfill analyze --ensemble %s\n",
      snakefile.c_str(), snakefile.c_str(), dir.c_str());
  return 0;
}

}  // namespace moldfill::app
