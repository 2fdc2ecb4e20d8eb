// No run is silently wrong: step counts past the allowed bound are errors (not wrapped ints), the
// summary counts the injections skipped at t = 0, a file-size limit (ulimit -f) ends a run with
// a message naming the file, the step and the cause and keeps the last checkpoint, and
// output.figures: false writes no figure data.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../common/process_util.h"
#include "../common/test_util.h"
#include "io/case_file.h"
#include "io/checkpoint.h"
#include "sim/Simulation.h"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using namespace moldfill::test;

const std::string reliability_case = small_filling_case(
    "small", "0.6", "0.6", "{interval: 0.1, fields: false, figures: false, checkpoint_interval: 0.2}");

TEST(StepBounds, SimulationRefusesMoreStepsThanAllowed) {
  // a case built in code skips the case file's checks: the simulation checks again, in 64 bits
  sim::Case c = io::parse_case(reliability_case, "small");
  c.time.end = 42949673;  // 4294967300 steps: 4 steps once wrapped to 32 bits
  try {
    sim::Simulation s(c);
    FAIL() << "constructed with " << s.n_steps() << " steps";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most 1000000000 steps"), std::string::npos) << e.what();
  }
  c = io::parse_case(reliability_case, "small");
  c.particles.injection->interval = 42949673.06;  // wrapped: every 10 steps
  EXPECT_THROW(sim::Simulation{c}, std::invalid_argument);
  c = io::parse_case(reliability_case, "small");
  c.time.dt = 1e-300;
  EXPECT_THROW(sim::Simulation{c}, std::invalid_argument);
}

TEST(StepBounds, RunWithTooManyStepsFailsBeforeStarting) {
  TempDir tmp;
  const fs::path log = tmp.path() / "log";
  EXPECT_EQ(run_moldfill_logged(
                {"run", "quick", "-o", (tmp.path() / "d").string(), "--set", "time.end=42949673"}, log),
            1)
      << read_text(log);
  EXPECT_NE(read_text(log).find("at most 1000000000 steps"), std::string::npos) << read_text(log);
  EXPECT_FALSE(fs::exists(tmp.path() / "d" / "log.csv"));
}

TEST(Summary, SkippedInjectionsIncludeTheFirstSet) {
  // a listed particle in the buffer zone: most of the first set (t = 0) is skipped
  TempDir tmp;
  const fs::path case_file = tmp.path() / "skips.yaml", d = tmp.path() / "d", log = tmp.path() / "log";
  std::ofstream(case_file) << R"(name: skips
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 8}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
particles:
  radius: 0.05
  injection: {per_set: 6, interval: 0.05, until: 0.05, seed: 3, min_gap: 0.01}
  list: [{x: 0.5, y: 0.5, radius: 0.3}]
time: {dt: 0.01, end: 0.1}
output: {interval: 0.05, fields: false, figures: false}
)";
  ASSERT_EQ(run_moldfill_logged({"run", case_file.string(), "-o", d.string(), "--quiet"}, log), 0)
      << read_text(log);
  // the first set at t = 0 in particles.csv (t,id,set,...)
  int first_set = 0;
  for (const auto& line : read_lines(d / "particles.csv")) {
    std::istringstream is(line);
    std::string t, id, set;
    std::getline(is, t, ','), std::getline(is, id, ','), std::getline(is, set, ',');
    if (t == "0" && set == "1") ++first_set;
  }
  const int skipped_at_0 = 6 - first_set;
  ASSERT_GT(skipped_at_0, 0) << "the listed particle no longer blocks the first set";
  long skipped_later = 0;
  const auto rows = read_lines(d / "log.csv");
  for (std::size_t k = 1; k < rows.size(); ++k)
    skipped_later += std::stol(rows[k].substr(rows[k].rfind(',') + 1));
  const auto s = nlohmann::json::parse(read_text(d / "summary.json"));
  EXPECT_EQ(s["skipped_injections"].get<long>(), skipped_at_0 + skipped_later)
      << skipped_at_0 << " skipped at t = 0, " << skipped_later << " later";
}

TEST(Figures, FalseWritesNoFigureData) {
  TempDir tmp;
  const fs::path d = tmp.path() / "d", log = tmp.path() / "log", case_file = tmp.path() / "small.yaml";
  std::ofstream(case_file) << reliability_case;
  ASSERT_EQ(run_moldfill_logged(
                {"run", case_file.string(), "-o", d.string(), "--quiet", "--set", "time.end=0.1"}, log),
            0)
      << read_text(log);
  EXPECT_FALSE(fs::exists(d / "figures" / "last_state.bin"));
}

// --- out of memory during a step -------------------------------------------------------------------

TEST(OutOfMemory, DuringAStepNamesTheStageTheStepAndTheLastCheckpoint) {
  // MOLDFILL_TEST_BAD_ALLOC=step:N throws std::bad_alloc in the flow solve of step N, as an
  // allocation past the memory available would
  TempDir tmp;
  const fs::path d = tmp.path() / "d", log = tmp.path() / "log", case_file = tmp.path() / "small.yaml";
  std::ofstream(case_file) << reliability_case;
  const int rc = run_moldfill_logged({"run", case_file.string(), "-o", d.string(), "--quiet"}, log,
                                     {"MOLDFILL_TEST_BAD_ALLOC=step:30"});
  const std::string out = read_text(log);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("error: step 30 (t = 0.3): out of memory (std::bad_alloc) in the flow solve"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("mesh"), std::string::npos) << out;
  EXPECT_NE(out.find("particles.collocation_points"), std::string::npos) << out;
  const std::string tag = "the last checkpoint: ";
  const auto at = out.find(tag);
  ASSERT_NE(at, std::string::npos) << out;
  const std::string checkpoint = out.substr(at + tag.size(), out.find('\n', at) - at - tag.size());
  EXPECT_NO_THROW(io::read_checkpoint(checkpoint)) << checkpoint;
  EXPECT_NEAR(io::read_checkpoint(checkpoint).state.t, 0.2, 1e-12);
}

// --- a file-size limit (ulimit -f): EFBIG like a full disk, never a silent SIGXFSZ death ----------

TEST(FileSizeLimit, EndsTheRunWithAMessageAndKeepsTheLastCheckpoint) {
  // probes.csv grows by about 10 KB an output (101 points): past 120 KB at t = 1.2, after the
  // checkpoints at t = 0.2, 0.4, ... (each about 64 KB)
  TempDir tmp;
  const fs::path d = tmp.path() / "d", log = tmp.path() / "log", case_file = tmp.path() / "small.yaml";
  std::ofstream(case_file) << reliability_case;
  const int rc =
      run_moldfill_in_bash("ulimit -f 120;",
                           {"run", case_file.string(), "-o", d.string(), "--quiet", "--set", "time.end=2",
                            "--set", "output.lines=[{from: [3, 0], to: [3, 1], n: 101}]"},
                           log);
  const std::string out = read_text(log);
  EXPECT_EQ(rc, 1) << "exit " << rc << " (" << -rc << " = SIGXFSZ is " << SIGXFSZ << "): " << out;
  EXPECT_NE(out.find("probes.csv"), std::string::npos) << out;
  EXPECT_NE(out.find("File too large"), std::string::npos) << out;
  EXPECT_NE(out.find("step "), std::string::npos) << out;
  EXPECT_NE(out.find("--restart"), std::string::npos) << out;
  // the newest checkpoint before the failure stays, named by the message
  const std::string tag = "the last checkpoint: ";
  const auto at = out.find(tag);
  ASSERT_NE(at, std::string::npos) << out;
  const std::string checkpoint = out.substr(at + tag.size(), out.find('\n', at) - at - tag.size());
  EXPECT_TRUE(fs::exists(checkpoint)) << checkpoint;
  EXPECT_NO_THROW(io::read_checkpoint(checkpoint)) << checkpoint;
}

TEST(FileSizeLimit, TwoProcessSolverReportsTheLimit) {
  // the worker's shared memory (a memfd sized by ftruncate) counts against the limit too
  TempDir tmp;
  const fs::path d = tmp.path() / "d", log = tmp.path() / "log", case_file = tmp.path() / "small.yaml";
  std::ofstream(case_file) << reliability_case;
  const int rc = run_moldfill_in_bash(
      "ulimit -f 400; export MOLDFILL_SPLIT_MIN=100;",
      {"run", case_file.string(), "-o", d.string(), "--quiet", "--threads", "2", "--set", "time.end=0.1"},
      log);
  const std::string out = read_text(log);
  EXPECT_EQ(rc, 1) << "exit " << rc << " (negative: killed by that signal): " << out;
  EXPECT_NE(out.find("File too large"), std::string::npos) << out;
  EXPECT_NE(out.find("ulimit -f"), std::string::npos) << out;
}

}  // namespace
}  // namespace moldfill
