// Restart (docs/method.md §2, §5): a run continued from a checkpoint writes, byte for byte, the
// uninterrupted run's particles.csv, front.csv, probes.csv, wall_contacts.csv and log.csv (its
// seconds column aside)
// and ends in the same state bit for bit; SIGINT/SIGTERM stop a run with a restartable
// checkpoint (exit 130/143); a run killed between a checkpoint's write and rename keeps the
// previous checkpoint and whole CSV files. Tiny cases (40 × 8, under a second a run in Release).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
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

// Injections at t = 0, 0.2, 0.4, 0.6, checkpoints at 0.2 and 0.4: a restart at 0.2 has two
// injections after it.
const char* restart_case = R"(name: tiny
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 8}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
particles:
  radius: 0.05
  injection: {per_set: 5, interval: 0.2, until: 0.6, seed: 3, min_gap: 0.01}
time: {dt: 0.01, end: 0.6}
output: {interval: 0.1, fields: true, figures: false, checkpoint_interval: 0.2, probes: [[2, 0.5], [1.5, 0.2]],
         lines: [{from: [3, 0], to: [3, 1], n: 5}]}
)";

/// docs/method.md §5: the files a restart reproduces byte for byte.
void expect_same_run_files(const fs::path& reference, const fs::path& other) {
  for (const char* f : {"particles.csv", "front.csv", "probes.csv", "wall_contacts.csv"}) {
    const std::string a = read_text(reference / f), b = read_text(other / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs between " << reference << " and " << other;
  }
  EXPECT_EQ(log_without_seconds(reference / "log.csv"), log_without_seconds(other / "log.csv"));
  for (const char* f : {"fields.pvd", "particles.pvd"})
    EXPECT_EQ(read_text(reference / f), read_text(other / f)) << f;
}

/// Every line ends with a newline and has the header's number of fields.
void expect_whole_csv(const fs::path& p) {
  const std::string text = read_text(p);
  ASSERT_FALSE(text.empty()) << p;
  EXPECT_EQ(text.back(), '\n') << p << " ends in a torn line";
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto n = std::count(line.begin(), line.end(), ',');
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), n) << p << " line " << row << ": " << line;
  }
}

class RestartTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = temp_dir("restart_suite");
    case_file_ = root_ / "tiny.yaml";
    std::ofstream(case_file_) << restart_case;
    reference_ = root_ / "reference";
    ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "-o", reference_.string(), "--quiet"},
                                  root_ / "reference.log"),
              0)
        << read_text(root_ / "reference.log");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  /// A copy of the reference run's directory (as a run would have left it at any later time).
  static fs::path copy_of_reference(const std::string& name) {
    const fs::path d = root_ / name;
    fs::remove_all(d);
    fs::copy(reference_, d, fs::copy_options::recursive);
    return d;
  }

  static inline fs::path root_, case_file_, reference_;
};

TEST_F(RestartTest, ReproducesTheUninterruptedRunByteForByte) {
  const fs::path dir = copy_of_reference("restarted");
  // a row torn by a killed run at the end of a table is dropped on restart
  std::ofstream(dir / "particles.csv", std::ios::app) << "0.55,3,1,1.2";
  ASSERT_TRUE(fs::exists(dir / "checkpoints" / "checkpoint_000020.h5"));
  const fs::path log = root_ / "restarted.log";
  ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart",
                                 (dir / "checkpoints" / "checkpoint_000020.h5").string(), "--quiet"},
                                log),
            0)
      << read_text(log);
  expect_same_run_files(reference_, dir);
  // the summary covers the whole run: its earlier steps come back from log.csv (without stages)
  const auto ref = nlohmann::json::parse(read_text(reference_ / "summary.json"));
  const auto re = nlohmann::json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(re["steps"], ref["steps"]);
  EXPECT_EQ(re["resumed_at_step"], 20);
  EXPECT_TRUE(ref["resumed_at_step"].is_null());
  EXPECT_EQ(re["seconds_per_step"]["stage_steps"].get<int>(), ref["steps"].get<int>() - 20);
  EXPECT_EQ(ref["seconds_per_step"]["stage_steps"], ref["steps"]);
  for (const char* k : {"picard_iterations_total", "picard_iterations_max"})
    EXPECT_EQ(re["solver"][k], ref["solver"][k]) << k;
  for (const char* k : {"overlaps", "dropped_points", "skipped_injections", "n_particles"})
    EXPECT_EQ(re[k], ref[k]) << k;
  EXPECT_GT(re["wall_time"].get<double>(), 0);
  // the state at t = 0.4 after a restart at 0.2 (an injection in between) is the same bit for bit
  EXPECT_TRUE(read_text(reference_ / "checkpoints" / "checkpoint_000040.h5") ==
              read_text(dir / "checkpoints" / "checkpoint_000040.h5"));
  // a second restart, from the newest checkpoint named by the directory
  ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart",
                                 (dir / "checkpoints" / "latest").string(), "--quiet"},
                                log),
            0)
      << read_text(log);
  expect_same_run_files(reference_, dir);
}

// Two disks driven at the bottom wall (prescribed, R = 0.05, no lubrication: contact below 0.025):
// A from y = 0.146 at v = −0.25 (near, gap ≤ R, from t = 0.184: step 0.19; contact from 0.284: 0.29),
// B from y = 0.353 at v = −1 (near from 0.253: 0.26; contact from 0.278: 0.28); a checkpoint at 0.2
// between A's first event and the others.
const char* contacts_case = R"(name: contacts
domain: {length: 2, height: 1, periodic_x: true}
mesh: {nx: 40, ny: 20}
fluid: {model: newtonian, viscosity: 1}
boundaries: {bottom: {type: no_slip}, top: {type: velocity, value: [1, 0]}}
particles:
  radius: 0.05
  list: [{x: 0.5, y: 0.146, motion: prescribed, velocity: [0, -0.25]},
         {x: 1.5, y: 0.353, motion: prescribed, velocity: [0, -1]}]
time: {dt: 0.01, end: 0.3}
output: {interval: 0.1, fields: false, figures: false, checkpoint_interval: 0.2}
)";

TEST_F(RestartTest, WallContactsAfterTheCheckpointAreCutAndRedone) {
  const fs::path c = root_ / "contacts.yaml", ref = root_ / "contacts-ref";
  std::ofstream(c) << contacts_case;
  const fs::path log = root_ / "contacts.log";
  ASSERT_EQ(run_moldfill_logged({"run", c.string(), "-o", ref.string(), "--quiet"}, log), 0)
      << read_text(log);
  const auto rows = read_lines(ref / "wall_contacts.csv");
  ASSERT_EQ(rows.size(), 5u) << read_text(ref / "wall_contacts.csv");
  EXPECT_EQ(rows[1].substr(0, 24), "0.19,19,0,0,bottom,near,");
  EXPECT_EQ(rows[2].substr(0, 24), "0.26,26,1,0,bottom,near,");
  EXPECT_EQ(rows[3].substr(0, 27), "0.28,28,1,0,bottom,contact,");
  EXPECT_EQ(rows[4].substr(0, 27), "0.29,29,0,0,bottom,contact,");
  // a restart at t = 0.2 (a copy of the finished run, as a killed run would have left it): the rows
  // from 0.2 on are cut and redone, A's near row is kept and not reported again
  const fs::path dir = root_ / "contacts-restarted";
  fs::remove_all(dir);
  fs::copy(ref, dir, fs::copy_options::recursive);
  ASSERT_EQ(run_moldfill_logged({"run", c.string(), "--restart",
                                 (dir / "checkpoints" / "checkpoint_000020.h5").string(), "--quiet"},
                                log),
            0)
      << read_text(log);
  EXPECT_EQ(read_text(dir / "wall_contacts.csv"), read_text(ref / "wall_contacts.csv"));
  // a run of a version without the file: its restart writes none (it would miss the earlier
  // steps' events), and the analysis falls back to the output times
  const fs::path old = root_ / "contacts-older";
  fs::remove_all(old);
  fs::copy(ref, old, fs::copy_options::recursive);
  fs::remove(old / "wall_contacts.csv");
  ASSERT_EQ(run_moldfill_logged({"run", c.string(), "--restart",
                                 (old / "checkpoints" / "checkpoint_000020.h5").string(), "--quiet"},
                                log),
            0)
      << read_text(log);
  EXPECT_FALSE(fs::exists(old / "wall_contacts.csv"));
  EXPECT_EQ(read_text(old / "particles.csv"), read_text(ref / "particles.csv"));
}

TEST_F(RestartTest, FinalStateIsBitIdentical) {
  // in process: the uninterrupted run's final state against one continued from t = 0.2
  const sim::Case c = io::parse_case(restart_case, "tiny");
  const fs::path dir = root_ / "in_process";
  fs::remove_all(dir);
  io::CheckpointWriter ckw(dir.string(), io::dump_case(c), 2);
  sim::Simulation whole(c);
  whole.run({&ckw});
  const std::string from = (dir / "checkpoints" / "checkpoint_000020.h5").string();
  io::CheckpointData d = io::read_checkpoint(from);
  EXPECT_EQ(d.state.step, 20);
  sim::Simulation continued(c, std::move(d.state));
  continued.run({});
  ASSERT_FALSE(whole.stopped() || continued.stopped());
  EXPECT_EQ(continued.state().particles.size(), whole.state().particles.size());
  EXPECT_EQ(continued.state().injection.n_sets, 4);
  // every member of the State, compared through its checkpoint bytes
  io::write_checkpoint((dir / "whole.h5").string(), whole.state(), "", 2);
  io::write_checkpoint((dir / "continued.h5").string(), continued.state(), "", 2);
  EXPECT_TRUE(read_text(dir / "whole.h5") == read_text(dir / "continued.h5"))
      << "the final states differ (t = " << whole.state().t << ")";
}

TEST_F(RestartTest, ContinuesAFinishedRunWithALaterEnd) {
  const fs::path dir = root_ / "shorter";
  fs::remove_all(dir);
  const fs::path log = root_ / "shorter.log";
  ASSERT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "-o", dir.string(), "--set", "time.end=0.4", "--quiet"}, log),
            0)
      << read_text(log);
  // a different case is refused, naming the key; so is an end time before the checkpoint
  EXPECT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "--restart", dir.string(), "--set", "mesh.nx=41"}, log),
            1);
  EXPECT_NE(read_text(log).find("mesh.nx is 40 in the checkpoint, 41 now"), std::string::npos)
      << read_text(log);
  EXPECT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "--restart", dir.string(), "--set", "time.dt=0.005"}, log),
            1);
  EXPECT_NE(read_text(log).find("time.dt"), std::string::npos) << read_text(log);
  EXPECT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart", dir.string(), "--set",
                                 "particles.injection.seed=4"},
                                log),
            1);
  EXPECT_NE(read_text(log).find("particles.injection.seed"), std::string::npos) << read_text(log);
  EXPECT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "--restart", dir.string(), "--set", "time.end=0.1"}, log),
            1);
  EXPECT_NE(read_text(log).find("before the checkpoint's time"), std::string::npos) << read_text(log);
  EXPECT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "--restart", dir.string(), "-o", reference_.string()}, log),
            1);
  EXPECT_NE(read_text(log).find("in its own directory"), std::string::npos) << read_text(log);
  // a new run into a directory holding one is refused without --overwrite
  EXPECT_EQ(run_moldfill_logged({"run", case_file_.string(), "-o", dir.string()}, log), 1);
  EXPECT_NE(read_text(log).find("--overwrite"), std::string::npos) << read_text(log);
  // a later end time is allowed: the finished run continues
  ASSERT_EQ(
      run_moldfill_logged(
          {"run", case_file_.string(), "--restart", dir.string(), "--set", "time.end=0.6", "--quiet"}, log),
      0)
      << read_text(log);
  expect_same_run_files(reference_, dir);
}

// A checkpoint of a version before particles.collocation_retraction had its rings at R (α = 0): its
// resolved case names no such key. Such a checkpoint continues with α = 0 when the case leaves the
// key out (its default now retracts the points), to the result of the uninterrupted α = 0 run.
TEST_F(RestartTest, ACheckpointFromBeforeTheRetractionKeyContinuesWithItsRings) {
  const fs::path whole = root_ / "alpha0", dir = root_ / "alpha0_old";
  fs::remove_all(whole);
  fs::remove_all(dir);
  const fs::path log = root_ / "alpha0.log";
  ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "-o", whole.string(), "--set",
                                 "particles.collocation_retraction=0", "--quiet"},
                                log),
            0)
      << read_text(log);
  fs::copy(whole, dir, fs::copy_options::recursive);
  // the checkpoint at t = 0.2 as the earlier version wrote it: without the key in its case
  const fs::path ck = dir / "checkpoints" / "checkpoint_000020.h5";
  io::CheckpointData d = io::read_checkpoint(ck.string());
  const std::string line = "  collocation_retraction: 0\n";
  const auto at = d.case_yaml.find(line);
  ASSERT_NE(at, std::string::npos) << d.case_yaml;
  d.case_yaml.erase(at, line.size());
  ASSERT_EQ(d.case_yaml.find("collocation_retraction"), std::string::npos);
  io::write_checkpoint(ck.string(), d.state, d.case_yaml, d.threads);
  ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart", ck.string()}, log), 0)
      << read_text(log);
  EXPECT_NE(read_text(log).find("continues with the collocation points at R"), std::string::npos)
      << read_text(log);
  expect_same_run_files(whole, dir);
  // another retraction than the checkpoint's rings is refused
  io::write_checkpoint(ck.string(), d.state, d.case_yaml, d.threads);
  EXPECT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart", ck.string(), "--set",
                                 "particles.collocation_retraction=0.05"},
                                log),
            1);
  EXPECT_NE(read_text(log).find("particles.collocation_retraction is 0 in the checkpoint, 0.05 now"),
            std::string::npos)
      << read_text(log);
}

// A checkpoint of a version before solver.energy names no such key in its case: it continues (as
// solver.energy: direct, the factorization its θ steps used) instead of being refused as another
// case.
TEST_F(RestartTest, ACheckpointFromBeforeTheEnergySolverKeyContinues) {
  const fs::path dir = root_ / "energy_old", log = root_ / "energy_old.log";
  fs::remove_all(dir);
  fs::copy(reference_, dir, fs::copy_options::recursive);
  const fs::path ck = dir / "checkpoints" / "checkpoint_000020.h5";
  io::CheckpointData d = io::read_checkpoint(ck.string());
  const std::string line = ", energy: auto";  // solver: {..., phi_limiter: true, energy: auto}
  const auto at = d.case_yaml.find(line);
  ASSERT_NE(at, std::string::npos) << d.case_yaml;
  d.case_yaml.erase(at, line.size());
  io::write_checkpoint(ck.string(), d.state, d.case_yaml, d.threads);
  ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart", ck.string(), "--quiet"}, log), 0)
      << read_text(log);
  expect_same_run_files(reference_, dir);
}

TEST_F(RestartTest, ContinuesAFinishedRunFromItsLastStep) {
  // A run ends at t = 0.35, neither a checkpoint time (0.2, 0.4) nor an output time (every 0.1):
  // its last step is checkpointed, so a longer run continues from t = 0.35, not from 0.2, and
  // equals the uninterrupted run to 0.6 (whose outputs have no row at 0.35).
  const fs::path dir = root_ / "ended_early", log = root_ / "ended_early.log";
  fs::remove_all(dir);
  ASSERT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "-o", dir.string(), "--set", "time.end=0.35", "--quiet"}, log),
            0)
      << read_text(log);
  const std::string latest = (dir / "checkpoints" / "latest").string();
  EXPECT_EQ(io::read_checkpoint(io::resolve_checkpoint_path(latest)).state.step, 35);
  ASSERT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "--restart", latest, "--set", "time.end=0.6", "--quiet"}, log),
            0)
      << read_text(log);
  EXPECT_EQ(nlohmann::json::parse(read_text(dir / "summary.json"))["resumed_at_step"], 35);
  expect_same_run_files(reference_, dir);
  // the fields written at t = 0.35 are gone with their .pvd entry
  auto names = [](const fs::path& d) {
    std::vector<std::string> v;
    for (const auto& f : fs::directory_iterator(d)) v.push_back(f.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(names(dir / "fields"), names(reference_ / "fields"));
}

// Without particles the solver's symbolic analysis is reused from step to step (and made anew at
// checkpoint times); a run continued from t = 0.35 starts with a fresh one where the uninterrupted
// run still reuses that of t = 0.2: the tables must not tell. Shear-thinning (the Picard loop
// reuses its first factorization within a step), one process and the two-process solver.
TEST_F(RestartTest, ContinuationFromALastStepIsByteExactWithSolverReuse) {
  const fs::path neat = root_ / "neat.yaml";
  std::ofstream(neat) << R"(name: neat
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 8}
fluid: {model: carreau-yasuda, eta0: 1, eta_inf: 0.2, lambda: 1.6, n: 0.2, a: 1.25}
filling: {inlet_velocity: 1, buffer_length: 1}
time: {dt: 0.01, end: 0.6}
output: {interval: 0.1, fields: false, figures: false, checkpoint_interval: 0.2, probes: [[2, 0.5], [1.5, 0.2]]}
)";
  for (const std::string threads : {"1", "2"}) {
    const std::vector<std::string> env = {"MOLDFILL_SPLIT_MIN=100"};  // split this small mesh with 2
    const fs::path ref = root_ / ("neat_whole_" + threads), dir = root_ / ("neat_continued_" + threads);
    const fs::path log = root_ / ("neat_" + threads + ".log");
    fs::remove_all(ref), fs::remove_all(dir);
    ASSERT_EQ(run_moldfill_logged({"run", neat.string(), "-o", ref.string(), "--quiet", "--threads", threads},
                                  log, env),
              0)
        << read_text(log);
    ASSERT_EQ(run_moldfill_logged({"run", neat.string(), "-o", dir.string(), "--set", "time.end=0.35",
                                   "--quiet", "--threads", threads},
                                  log, env),
              0)
        << read_text(log);
    ASSERT_EQ(
        run_moldfill_logged({"run", neat.string(), "--restart", (dir / "checkpoints" / "latest").string(),
                             "--set", "time.end=0.6", "--quiet", "--threads", threads},
                            log, env),
        0)
        << read_text(log);
    EXPECT_EQ(nlohmann::json::parse(read_text(dir / "summary.json"))["resumed_at_step"], 35) << threads;
    expect_same_run_files(ref, dir);
  }
}

TEST_F(RestartTest, SigintLeavesARestartableCheckpoint) {
  const fs::path dir = root_ / "interrupted", log = root_ / "interrupted.log";
  fs::remove_all(dir);
  // a long run (end 50), interrupted once its first checkpoint is on disk
  const pid_t pid = spawn_moldfill(
      {"run", case_file_.string(), "-o", dir.string(), "--set", "time.end=50", "--quiet"}, log);
  ASSERT_GT(pid, 0);
  if (!wait_until([&] { return fs::exists(dir / "checkpoints" / "checkpoint_000020.h5"); }, 300)) {
    kill(pid, SIGKILL);
    wait_for_exit(pid);
    FAIL() << "no checkpoint appeared: " << read_text(log);
  }
  ASSERT_EQ(kill(pid, SIGINT), 0);
  ASSERT_EQ(wait_for_exit(pid), 130) << read_text(log);
  const std::string out = read_text(log);
  EXPECT_NE(out.find("stopped by SIGINT"), std::string::npos) << out;
  const auto at = out.find("continue with:\n  ");
  ASSERT_NE(at, std::string::npos) << out;
  std::string command = out.substr(at + 17);
  command = command.substr(0, command.find('\n'));
  EXPECT_NE(command.find("--restart"), std::string::npos) << command;
  // the checkpoint of the stop: the newest, loadable
  const std::string newest = io::resolve_checkpoint_path(dir.string());
  const io::CheckpointData d = io::read_checkpoint(newest);
  EXPECT_GE(d.state.step, 20);
  EXPECT_NE(command.find(newest), std::string::npos) << command << " vs " << newest;
  for (const char* f : {"particles.csv", "front.csv", "probes.csv", "log.csv"}) expect_whole_csv(dir / f);
  // the printed command continues the run; to a reference end time past the stop, and equal to
  // an uninterrupted run to that end
  const double t_end = std::ceil((d.state.t + 0.25) * 10) / 10;
  char end_arg[64];
  std::snprintf(end_arg, sizeof end_arg, "time.end=%.1f", t_end);
  const std::string bin = MOLDFILL_BINARY;
  ASSERT_EQ(command.rfind("moldfill ", 0), 0u) << command;
  const std::string shell = "'" + bin + "'" + command.substr(8) + " --set " + end_arg + " --quiet > '" +
                            (root_ / "continued.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(shell.c_str()), 0) << shell << "\n" << read_text(root_ / "continued.log");
  const fs::path ref = root_ / "reference_to_end";
  fs::remove_all(ref);
  ASSERT_EQ(
      run_moldfill_logged({"run", case_file_.string(), "-o", ref.string(), "--set", end_arg, "--quiet"}, log),
      0)
      << read_text(log);
  expect_same_run_files(ref, dir);
}

TEST_F(RestartTest, SigtermExits143WithACheckpoint) {
  const fs::path dir = root_ / "terminated", log = root_ / "terminated.log";
  fs::remove_all(dir);
  const pid_t pid = spawn_moldfill(
      {"run", case_file_.string(), "-o", dir.string(), "--set", "time.end=50", "--quiet"}, log);
  ASSERT_GT(pid, 0);
  if (!wait_until([&] { return fs::exists(dir / "checkpoints" / "checkpoint_000020.h5"); }, 300)) {
    kill(pid, SIGKILL);
    wait_for_exit(pid);
    FAIL() << "no checkpoint appeared: " << read_text(log);
  }
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  ASSERT_EQ(wait_for_exit(pid), 143) << read_text(log);
  EXPECT_NE(read_text(log).find("stopped by SIGTERM"), std::string::npos) << read_text(log);
  EXPECT_GE(io::read_checkpoint(io::resolve_checkpoint_path(dir.string())).state.step, 20);
}

TEST_F(RestartTest, AbortBetweenWriteAndRenameKeepsThePreviousCheckpoint) {
  const fs::path dir = root_ / "aborted", log = root_ / "aborted.log";
  fs::remove_all(dir);
  // killed while writing the second checkpoint (t = 0.4), after the write, before the rename
  EXPECT_EQ(run_moldfill_logged({"run", case_file_.string(), "-o", dir.string(), "--quiet"}, log,
                                {"MOLDFILL_TEST_ABORT_AFTER_WRITE=checkpoint:2"}),
            -SIGABRT)
      << read_text(log);
  const fs::path ck = dir / "checkpoints";
  EXPECT_TRUE(fs::exists(ck / "checkpoint_000040.h5.tmp"));
  EXPECT_FALSE(fs::exists(ck / "checkpoint_000040.h5"));
  const std::string newest = io::resolve_checkpoint_path(dir.string());
  EXPECT_EQ(fs::path(newest).filename(), "checkpoint_000020.h5");
  EXPECT_EQ(io::read_checkpoint(newest).state.step, 20);
  for (const char* f : {"particles.csv", "front.csv", "probes.csv", "log.csv"}) expect_whole_csv(dir / f);
  // and the run continues from it to the uninterrupted run's files
  ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart", dir.string(), "--quiet"}, log), 0)
      << read_text(log);
  expect_same_run_files(reference_, dir);
  EXPECT_TRUE(fs::exists(ck / "checkpoint_000040.h5"));
}

TEST_F(RestartTest, FullDiskStopsTheRunWithAMessage) {
  // RLIMIT_FSIZE (SIGXFSZ ignored) makes writes past 62 KiB fail with EFBIG, as a full disk would
  // fail them with ENOSPC: the first checkpoint (64 KB) cannot be written
  const fs::path dir = root_ / "full", log = root_ / "full.log";
  fs::remove_all(dir);
  const std::string cmd = "trap '' XFSZ; ulimit -f 62; '" + std::string(MOLDFILL_BINARY) + "' run '" +
                          case_file_.string() + "' -o '" + dir.string() +
                          "' --set output.fields=false --quiet > '" + log.string() + "' 2>&1";
  const int status = std::system(("bash -c \"" + cmd + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << read_text(log);
  EXPECT_EQ(WEXITSTATUS(status), 1) << read_text(log);
  EXPECT_NE(read_text(log).find("error: "), std::string::npos) << read_text(log);
  for (const auto& f : fs::directory_iterator(dir / "checkpoints")) ADD_FAILURE() << "left " << f.path();
}

// The hostile user's test: kill -9, SIGINT and SIGTERM at random steps of one run, each followed
// by --restart from the newest checkpoint (or a new run when none is there yet); the tables end
// equal, byte for byte, to the uninterrupted run's. MOLDFILL_TEST_SEED=N repeats a sequence.
TEST_F(RestartTest, RandomKillsAndRestartsEqualTheUninterruptedRun) {
  unsigned seed = std::random_device{}();
  if (const char* s = std::getenv("MOLDFILL_TEST_SEED")) seed = static_cast<unsigned>(std::stoul(s));
  SCOPED_TRACE("MOLDFILL_TEST_SEED=" + std::to_string(seed));
  std::mt19937 gen(seed);
  const fs::path dir = root_ / "killed", log = root_ / "killed.log";
  fs::remove_all(dir);
  auto steps_done = [&] { return static_cast<int>(read_lines(dir / "log.csv").size()) - 1; };
  auto has_checkpoint = [&] { return !io::list_checkpoints((dir / "checkpoints").string()).empty(); };
  auto command = [&] {
    return has_checkpoint()
               ? std::vector<std::string>{"run", case_file_.string(), "--restart", dir.string(), "--quiet"}
               : std::vector<std::string>{"run",        case_file_.string(), "-o",
                                          dir.string(), "--overwrite",       "--quiet"};
  };
  std::string history;
  for (const int sig : {SIGKILL, SIGINT, SIGKILL, SIGTERM, SIGKILL}) {
    const int from = std::max(0, steps_done());
    if (from >= 58) break;
    const int target = std::uniform_int_distribution<int>(from + 1, 58)(gen);
    const pid_t pid = spawn_moldfill(command(), log);
    ASSERT_GT(pid, 0);
    int status = 0;
    bool exited = false;
    while (steps_done() < target) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    history += " signal " + std::to_string(sig) + " at step " + std::to_string(steps_done());
    if (exited) {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << history << "\n" << read_text(log);
      break;  // finished before the signal
    }
    kill(pid, sig);
    const int rc = wait_for_exit(pid);
    EXPECT_TRUE(rc == -sig || rc == 0 || (sig == SIGINT && rc == 130) || (sig == SIGTERM && rc == 143))
        << "exit " << rc << history << "\n"
        << read_text(log);
  }
  ASSERT_EQ(run_moldfill_logged(command(), log), 0) << history << "\n" << read_text(log);
  SCOPED_TRACE(history);
  expect_same_run_files(reference_, dir);
}

// The same with the two-process solver (--threads 2, the default, forced to split this small
// mesh): the worker's state across steps is reset at checkpoint times too.
TEST_F(RestartTest, TwoProcessSolverRestartsByteForByte) {
  const std::vector<std::string> env = {"MOLDFILL_SPLIT_MIN=100"};
  const fs::path ref = root_ / "split_reference", dir = root_ / "split_restarted";
  fs::remove_all(ref);
  ASSERT_EQ(run_moldfill_logged({"run", case_file_.string(), "-o", ref.string(), "--quiet", "--threads", "2"},
                                root_ / "split_reference.log", env),
            0)
      << read_text(root_ / "split_reference.log");
  // the split changes round-off only: the particles' table differs from one process's
  EXPECT_FALSE(read_text(ref / "particles.csv") == read_text(reference_ / "particles.csv"))
      << "MOLDFILL_SPLIT_MIN did not make the solver split";
  fs::remove_all(dir);
  fs::copy(ref, dir, fs::copy_options::recursive);
  ASSERT_EQ(run_moldfill_logged(
                {"run", case_file_.string(), "--restart",
                 (dir / "checkpoints" / "checkpoint_000020.h5").string(), "--quiet", "--threads", "2"},
                root_ / "split_restarted.log", env),
            0)
      << read_text(root_ / "split_restarted.log");
  expect_same_run_files(ref, dir);
}

TEST_F(RestartTest, ExtendsTheEndTimeOfACaseWithTheDefaultInjectionEnd) {
  // particles.injection.until left at its default (time.end): a run to 0.4 continued to 0.6 keeps it a
  // default, re-resolved to the new end, and equals the uninterrupted run to 0.6 (until = end = 0.6)
  std::string text = restart_case;
  const std::string until = " until: 0.6,";
  ASSERT_NE(text.find(until), std::string::npos);
  text.erase(text.find(until), until.size());
  const fs::path case_file = root_ / "default_until.yaml", dir = root_ / "default_until";
  std::ofstream(case_file) << text;
  fs::remove_all(dir);
  const fs::path log = root_ / "default_until.log";
  ASSERT_EQ(run_moldfill_logged(
                {"run", case_file.string(), "-o", dir.string(), "--set", "time.end=0.4", "--quiet"}, log),
            0)
      << read_text(log);
  // a value the user sets is still compared
  EXPECT_EQ(run_moldfill_logged({"run", case_file.string(), "--restart", dir.string(), "--set",
                                 "time.end=0.6", "--set", "particles.injection.until=0.5"},
                                log),
            1);
  EXPECT_NE(read_text(log).find("particles.injection.until is 0.4 in the checkpoint, 0.5 now"),
            std::string::npos)
      << read_text(log);
  ASSERT_EQ(
      run_moldfill_logged(
          {"run", case_file.string(), "--restart", dir.string(), "--set", "time.end=0.6", "--quiet"}, log),
      0)
      << read_text(log);
  expect_same_run_files(reference_, dir);
}

}  // namespace
}  // namespace moldfill
