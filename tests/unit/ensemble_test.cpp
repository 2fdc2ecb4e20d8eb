// moldfill ensemble (docs/method.md "Ensembles"): the seed streams (independent, reproducible,
// --first-seed continuing the sequence), the case files (one per seed, rewritten only when their
// content changes), the errors; and, with snakemake installed, the workflow on a tiny case: an
// interrupted seed continues from its checkpoint, a finished one is not rerun.
#include "app/ensemble.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/process_util.h"
#include "../common/test_util.h"
#include "io/case_file.h"
#include "nlohmann/json.hpp"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using app::member_seed;
using app::SeedStream;
using namespace moldfill::test;

TEST(EnsembleSeeds, SplitMixIsTheReferenceGenerator) {
  // SplitMix64 from state 0 (x_i = i * golden): the reference outputs of Vigna's splitmix64.c
  // for seed 0 are 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4, 0x06C45D188009454F
  const std::uint64_t g = 0x9E3779B97F4A7C15ULL;
  EXPECT_EQ(app::splitmix64_mix(1 * g), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(app::splitmix64_mix(2 * g), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(app::splitmix64_mix(3 * g), 0x06C45D188009454FULL);
  EXPECT_EQ(member_seed(SeedStream::injection, 1), 0xE220A839u);
  EXPECT_EQ(member_seed(SeedStream::injection, 2), 0x6E789E6Au);
}

TEST(EnsembleSeeds, StreamsAreIndependentAndReproducible) {
  std::set<std::uint32_t> inj, rnd, all;
  const int n = 10000;
  for (std::uint64_t k = 1; k <= n; ++k) {
    inj.insert(member_seed(SeedStream::injection, k));
    rnd.insert(member_seed(SeedStream::random, k));
    EXPECT_EQ(member_seed(SeedStream::injection, k), member_seed(SeedStream::injection, k));
  }
  all.insert(inj.begin(), inj.end());
  all.insert(rnd.begin(), rnd.end());
  EXPECT_EQ(inj.size(), std::size_t(n));  // no seed twice within a stream
  EXPECT_EQ(rnd.size(), std::size_t(n));
  EXPECT_EQ(all.size(), std::size_t(2 * n));  // nor across the streams
  // no lag relation either: the random stream is not the injection stream shifted by a few members
  for (std::uint64_t lag = 0; lag < 100; ++lag)
    EXPECT_NE(member_seed(SeedStream::random, 1), member_seed(SeedStream::injection, 1 + lag));
  // the low and high halves of the seeds are balanced (each bit set in about half of the members)
  for (int bit = 0; bit < 32; ++bit) {
    int set = 0;
    for (std::uint64_t k = 1; k <= n; ++k) set += (member_seed(SeedStream::random, k) >> bit) & 1u;
    EXPECT_NEAR(set / double(n), 0.5, 0.03) << "bit " << bit;
  }
}

// 40 x 8, sets at t = 0, 0.2, 0.4, checkpoints at 0.2 and 0.4: about a second a seed
const std::string tiny_case =
    small_filling_case("tiny-ensemble", "0.4", "0.6",
                       "{interval: 0.1, fields: false, figures: false, checkpoint_interval: 0.2}");

app::EnsembleOptions options(const fs::path& dir, const fs::path& case_file, long n, long first = 1) {
  app::EnsembleOptions o;
  o.case_arg = case_file.string();
  o.seeds = n;
  o.first_seed = first;
  o.dir = (dir / "ens").string();
  o.moldfill_binary = MOLDFILL_BINARY;
  o.sets = {"particles.random={count: 3, region: [1.2, 1.8], seed: 1, min_gap: 0.02}"};
  return o;
}

TEST(Ensemble, CaseFilesCarryTheStreamsSeedsAndFirstSeedContinues) {
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << tiny_case;
  const auto w = app::write_ensemble(options(tmp.path(), cf, 3));
  ASSERT_EQ(w.written.size(), 3u);
  EXPECT_TRUE(w.snakefile_written);
  const fs::path ens = tmp.path() / "ens";
  for (long k = 1; k <= 3; ++k) {
    const sim::Case c = io::load_case((ens / "cases" / (app::member_name(k) + ".yaml")).string());
    EXPECT_EQ(c.particles.injection->seed, member_seed(SeedStream::injection, k));
    EXPECT_EQ(c.particles.random->seed, member_seed(SeedStream::random, k));
    EXPECT_EQ(c.nx, 40);
  }
  // seeds 4-5 later: the same files a --seeds 5 ensemble holds
  const auto w2 = app::write_ensemble(options(tmp.path(), cf, 2, 4));
  EXPECT_EQ(w2.written.size(), 2u);
  EXPECT_FALSE(w2.snakefile_written);
  const fs::path other = tmp.path() / "other";
  app::write_ensemble(options(other, cf, 5));
  for (long k = 1; k <= 5; ++k) {
    const std::string name = "cases/" + app::member_name(k) + ".yaml";
    EXPECT_EQ(read_text(ens / name), read_text(other / "ens" / name)) << name;
  }
  EXPECT_EQ(read_text(ens / "Snakefile"), read_text(other / "ens" / "Snakefile"));
}

TEST(Ensemble, CaseFileRewrittenOnlyWhenItsContentChanges) {
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << tiny_case;
  app::write_ensemble(options(tmp.path(), cf, 2));
  const fs::path f1 = tmp.path() / "ens" / "cases" / "seed-0001.yaml";
  const fs::path f2 = tmp.path() / "ens" / "cases" / "seed-0002.yaml";
  const fs::path snake = tmp.path() / "ens" / "Snakefile";
  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (const auto& p : {f1, f2, snake}) fs::last_write_time(p, old);
  // the same ensemble again: nothing touched
  const auto w = app::write_ensemble(options(tmp.path(), cf, 2));
  EXPECT_TRUE(w.written.empty());
  EXPECT_EQ(w.unchanged.size(), 2u);
  EXPECT_FALSE(w.snakefile_written);
  for (const auto& p : {f1, f2, snake}) EXPECT_EQ(fs::last_write_time(p), old) << p;
  // a damaged file is put right, the other one stays
  std::ofstream(f2, std::ios::app) << "# edited\n";
  fs::last_write_time(f2, old);
  const auto w2 = app::write_ensemble(options(tmp.path(), cf, 2));
  ASSERT_EQ(w2.written.size(), 1u);
  EXPECT_EQ(fs::path(w2.written[0]).filename(), "seed-0002.yaml");
  EXPECT_EQ(fs::last_write_time(f1), old);
  EXPECT_NE(fs::last_write_time(f2), old);
  EXPECT_EQ(read_text(f2).find("# edited"), std::string::npos);
}

void expect_error(const app::EnsembleOptions& o, const std::string& part) {
  try {
    app::write_ensemble(o);
    ADD_FAILURE() << "no error, expected one with '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Ensemble, ClearErrors) {
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << tiny_case;
  expect_error(options(tmp.path(), cf, 0), "--seeds must be an integer from 1 to 999999, got 0");
  expect_error(options(tmp.path(), cf, 2, 0), "--first-seed must be an integer from 1 to 999999, got 0");
  // no overflow of S + N - 1 (the command line bounds each; the library checks the sum)
  expect_error(options(tmp.path(), cf, app::kMaxSeed, 2),
               "the last seed, --first-seed + --seeds - 1 = 1000000");
  auto unknown = options(tmp.path(), cf, 2);
  unknown.case_arg = "no-such-case";
  expect_error(unknown, "no-such-case");
  auto seeded = options(tmp.path(), cf, 2);
  seeded.sets.push_back("particles.injection.seed=4");
  expect_error(seeded, "particles.injection.seed is drawn per seed");
  app::write_ensemble(options(tmp.path(), cf, 2));
  auto other = options(tmp.path(), cf, 2);
  other.sets.push_back("mesh.nx=30");
  expect_error(other, "holds an ensemble of another case (mesh.nx is 40 in the ensemble, 30 now");
  auto neat = options(tmp.path(), cf, 2);
  neat.dir = (tmp.path() / "neat").string();
  neat.sets = {"particles.injection=null"};
  expect_error(neat, "has neither particles.injection nor particles.random");
  fs::create_directories(tmp.path() / "busy");
  std::ofstream(tmp.path() / "busy" / "notes.txt") << "x";
  auto busy = options(tmp.path(), cf, 2);
  busy.dir = (tmp.path() / "busy").string();
  expect_error(busy, "not an ensemble directory");
}

/// Runs a shell command in dir, its output to dir/<log>; the exit code.
int sh(const fs::path& dir, const std::string& cmd, const std::string& log) {
  const std::string full = "cd '" + dir.string() + "' && " + cmd + " > '" + (dir / log).string() + "' 2>&1";
  const int rc = std::system(full.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The commands `moldfill ensemble` prints work when pasted, also for a directory with spaces and
// quotes in its name (they were printed unquoted).
TEST(Ensemble, TheCommandsItPrintsCanBePasted) {
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << tiny_case;
  const fs::path dir = tmp.path() / "sp ace" / "it's 1";
  const fs::path log = tmp.path() / "ensemble.log";
  ASSERT_EQ(run_moldfill_logged({"ensemble", cf.string(), "--seeds", "1", "-o", dir.string()}, log), 0)
      << read_text(log);
  const std::string out = read_text(log);
  EXPECT_NE(out.find("1 case file written"), std::string::npos) << out;
  const std::string here = "run the seeds here with\n  ";
  const auto at = out.find(here);
  ASSERT_NE(at, std::string::npos) << out;
  const std::string cmd = out.substr(at + here.size(), out.find('\n', at + here.size()) - at - here.size());
  EXPECT_EQ(cmd, "snakemake -s '" + (tmp.path() / "sp ace").string() + "/it'\\''s 1/Snakefile' --cores 2");
  if (sh(tmp.path(), "snakemake --version", "version.log") != 0) GTEST_SKIP() << "snakemake is not installed";
  ASSERT_EQ(sh(tmp.path(), cmd + " -n", "pasted.log"), 0) << read_text(tmp.path() / "pasted.log");
}

/// The count of `rule` in the job table of a `snakemake -n` output ("seed  2"); 0 without one.
int planned_jobs(const std::string& dry_run, const std::string& rule) {
  std::istringstream in(dry_run);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string name;
    int count = 0;
    if (words >> name >> count && name == rule) return count;
  }
  return 0;
}

int count_of(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto p = text.find(part); p != std::string::npos; p = text.find(part, p + 1)) ++n;
  return n;
}

TEST(EnsembleWorkflow, InterruptedSeedContinuesFromItsCheckpointAndFinishedSeedsAreNotRerun) {
  if (std::system("snakemake --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "snakemake is not installed (Debian package snakemake, make deps installs it)";
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << tiny_case;
  auto opt = options(tmp.path(), cf, 2);
  opt.sets.clear();  // injection only
  app::write_ensemble(opt);
  const fs::path ens = tmp.path() / "ens";
  ASSERT_EQ(sh(tmp.path(), "snakemake -s ens/Snakefile --cores 2", "first.log"), 0)
      << read_text(tmp.path() / "first.log");
  for (long k = 1; k <= 2; ++k) {
    const fs::path run = ens / app::member_name(k);
    ASSERT_TRUE(fs::exists(run / "summary.json")) << run;
    EXPECT_EQ(count_of(read_text(ens / "logs" / (app::member_name(k) + ".log")), ": starting, 2 threads"), 1);
  }
  // seed 2 interrupted after its checkpoint at t = 0.4: no summary.json, no later checkpoint
  const fs::path s2 = ens / "seed-0002";
  const std::string particles = read_text(s2 / "particles.csv");
  fs::remove(s2 / "summary.json");
  fs::remove(s2 / "checkpoints" / "checkpoint_000060.h5");
  ASSERT_TRUE(fs::exists(s2 / "checkpoints" / "checkpoint_000040.h5"));
  // the ensemble written again (the same case: no case file touched), then a dry run: seed 2 only
  const auto summary_time = [&](long k) {
    return fs::last_write_time(ens / app::member_name(k) / "summary.json");
  };
  const auto t1 = summary_time(1);
  EXPECT_TRUE(app::write_ensemble(opt).written.empty());
  ASSERT_EQ(sh(tmp.path(), "snakemake -s ens/Snakefile --cores 2 -n", "dry.log"), 0);
  const std::string dry = read_text(tmp.path() / "dry.log");
  EXPECT_EQ(planned_jobs(dry, "seed"), 1) << dry;
  EXPECT_NE(dry.find("seed=0002"), std::string::npos) << dry;
  ASSERT_EQ(sh(tmp.path(), "snakemake -s ens/Snakefile --cores 2", "second.log"), 0)
      << read_text(tmp.path() / "second.log");
  const std::string log2 = read_text(ens / "logs" / "seed-0002.log");
  EXPECT_EQ(count_of(log2, "seed 0002: continuing from seed-0002/checkpoints/latest"), 1) << log2;
  const nlohmann::json summary = nlohmann::json::parse(read_text(s2 / "summary.json"));
  EXPECT_EQ(summary["resumed_at_step"], 40) << summary.dump(1);
  EXPECT_EQ(read_text(s2 / "particles.csv"), particles);  // the continuation equals the first run
  // the finished seed: not rerun (summary.json untouched, one start in its log)
  EXPECT_EQ(summary_time(1), t1);
  EXPECT_EQ(count_of(read_text(ens / "logs" / "seed-0001.log"), "== "), 1);
  // and nothing is left to do
  ASSERT_EQ(sh(tmp.path(), "snakemake -s ens/Snakefile --cores 2 -n", "dry2.log"), 0);
  EXPECT_EQ(planned_jobs(read_text(tmp.path() / "dry2.log"), "seed"), 0)
      << read_text(tmp.path() / "dry2.log");
}

}  // namespace
}  // namespace moldfill
