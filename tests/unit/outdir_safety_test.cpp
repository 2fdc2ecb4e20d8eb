// The output directory belongs to the user: a run removes or replaces only files that moldfill
// wrote there (listed in OUTDIR/.moldfill-manifest, or, in a run directory written before the
// manifest existed, the files of its outputs), refuses anything else naming the file, and holds
// an exclusive lock on OUTDIR for the whole run (a second run is refused with the holder's pid).
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/process_util.h"
#include "../common/test_util.h"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using namespace moldfill::test;

// 10 steps on a 40 × 8 mesh with one set of particles: a fraction of a second
const std::string outdir_case = small_filling_case(
    "small", "0.6", "0.1", "{interval: 0.05, fields: true, figures: true, checkpoint_interval: 0.05}");

class OutdirSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    case_file_ = tmp_.path() / "small.yaml";
    std::ofstream(case_file_) << outdir_case;
  }
  int run(const fs::path& outdir, std::vector<std::string> extra = {}, const fs::path* case_file = nullptr) {
    std::vector<std::string> args = {"run", (case_file ? *case_file : case_file_).string(), "-o",
                                     outdir.string(), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_moldfill_logged(args, log_);
  }
  std::string log() const { return read_text(log_); }
  /// Whether the spawned run pid has written steps into dir's log.csv within 300 s; if not, it is
  /// killed (so that a failing test leaves no process behind).
  static bool started_steps(pid_t pid, const fs::path& dir) {
    if (wait_until([&] { return read_lines(dir / "log.csv").size() >= 4; }, 300)) return true;
    kill(pid, SIGKILL);
    wait_for_exit(pid);
    return false;
  }
  static void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }

  TempDir tmp_;
  fs::path case_file_, log_ = tmp_.path() / "run.log";
};

TEST_F(OutdirSafety, OverwriteInADirectoryWithoutARunKeepsEveryFile) {
  // the reproduction: a user's thesis.csv, figures/my_plot.png and the case file itself
  const fs::path d = tmp_.path() / "d";
  write(d / "thesis.csv", "x\n");
  write(d / "figures" / "my_plot.png", "not a png\n");
  const fs::path case_in_d = d / "particles-dense.yaml";
  fs::copy_file(case_file_, case_in_d);
  ASSERT_EQ(run(d, {"--overwrite"}, &case_in_d), 0) << log();
  EXPECT_EQ(read_text(d / "thesis.csv"), "x\n");
  EXPECT_EQ(read_text(d / "figures" / "my_plot.png"), "not a png\n");
  EXPECT_EQ(read_text(case_in_d), outdir_case);
  EXPECT_TRUE(fs::exists(d / "summary.json")) << log();
}

TEST_F(OutdirSafety, RefusesToReplaceAFileItDidNotWrite) {
  // a user's particles.csv and case.yaml in a directory without a run: never replaced
  const fs::path d = tmp_.path() / "d";
  write(d / "particles.csv", "mine\n");
  write(d / "case.yaml", "mine too\n");
  for (const bool overwrite : {false, true}) {
    EXPECT_EQ(run(d, overwrite ? std::vector<std::string>{"--overwrite"} : std::vector<std::string>{}), 1)
        << log();
    EXPECT_NE(log().find((d / "case.yaml").string()), std::string::npos) << log();
    EXPECT_NE(log().find("not written by moldfill"), std::string::npos) << log();
    EXPECT_EQ(read_text(d / "particles.csv"), "mine\n");
    EXPECT_EQ(read_text(d / "case.yaml"), "mine too\n");
    EXPECT_FALSE(fs::exists(d / "log.csv"));
  }
}

TEST_F(OutdirSafety, OverwriteReplacesItsOwnRunAndNothingElse) {
  const fs::path d = tmp_.path() / "d";
  ASSERT_EQ(run(d, {"--set", "time.end=0.2"}), 0) << log();
  ASSERT_TRUE(fs::exists(d / "fields" / "fields_000020.vtu"));
  ASSERT_TRUE(fs::exists(d / ".moldfill-manifest"));
  // the user's files in and beside the run's folders
  write(d / "figures" / "my_plot.png", "mine\n");
  write(d / "fields" / "README", "mine\n");
  write(d / "notes.txt", "mine\n");
  // without --overwrite, a run directory is refused as before
  EXPECT_EQ(run(d), 1);
  EXPECT_NE(log().find("--overwrite"), std::string::npos) << log();
  // a shorter run: the earlier run's later outputs go, the user's files stay
  ASSERT_EQ(run(d, {"--overwrite"}), 0) << log();
  EXPECT_FALSE(fs::exists(d / "fields" / "fields_000020.vtu"));
  EXPECT_FALSE(fs::exists(d / "checkpoints" / "checkpoint_000015.h5"));
  EXPECT_TRUE(fs::exists(d / "fields" / "fields_000010.vtu"));
  for (const auto& f : {d / "figures" / "my_plot.png", d / "fields" / "README", d / "notes.txt"})
    EXPECT_EQ(read_text(f), "mine\n") << f;
}

TEST_F(OutdirSafety, RunDirectoryWithoutAManifestIsStillRecognised) {
  // a run directory written before the manifest existed: recognised by summary.json / log.csv,
  // its outputs replaced, anything else kept
  const fs::path d = tmp_.path() / "d";
  ASSERT_EQ(run(d, {"--set", "time.end=0.2"}), 0) << log();
  fs::remove(d / ".moldfill-manifest");
  write(d / "thesis.csv", "mine\n");
  write(d / "figures" / "my_plot.png", "mine\n");
  EXPECT_EQ(run(d), 1);
  EXPECT_NE(log().find("--overwrite"), std::string::npos) << log();
  ASSERT_EQ(run(d, {"--overwrite"}), 0) << log();
  EXPECT_FALSE(fs::exists(d / "fields" / "fields_000020.vtu"));
  EXPECT_EQ(read_text(d / "thesis.csv"), "mine\n");
  EXPECT_EQ(read_text(d / "figures" / "my_plot.png"), "mine\n");
  EXPECT_TRUE(fs::exists(d / ".moldfill-manifest"));
}

TEST_F(OutdirSafety, ForeignFileWithAnOutputsNameInARunDirectoryStopsOverwrite) {
  // wall_arrivals.csv (an output of analyze) that moldfill did not write: --overwrite refuses,
  // naming it, and removes nothing
  const fs::path d = tmp_.path() / "d";
  ASSERT_EQ(run(d), 0) << log();
  write(d / "wall_arrivals.csv", "mine\n");
  EXPECT_EQ(run(d, {"--overwrite"}), 1) << log();
  EXPECT_NE(log().find((d / "wall_arrivals.csv").string()), std::string::npos) << log();
  EXPECT_EQ(read_text(d / "wall_arrivals.csv"), "mine\n");
  EXPECT_TRUE(fs::exists(d / "log.csv"));
  EXPECT_TRUE(fs::exists(d / "summary.json"));
}

TEST_F(OutdirSafety, OverwriteAfterAnalyzeAndFigures) {
  // what analyze and figures write into a run directory is recorded as moldfill's own
  const fs::path d = tmp_.path() / "d";
  ASSERT_EQ(run(d, {"--set", "time.end=0.2"}), 0) << log();
  ASSERT_EQ(run_moldfill_logged({"analyze", d.string()}, log_), 0) << log();
  ASSERT_TRUE(fs::exists(d / "analysis.json"));
  ASSERT_EQ(run_moldfill_logged({"figures", d.string()}, log_), 0) << log();
  ASSERT_EQ(run(d, {"--overwrite"}), 0) << log();
  EXPECT_FALSE(fs::exists(d / "analysis.json"));
  EXPECT_FALSE(fs::exists(d / "wall_arrivals.csv"));
}

// --- the lock ------------------------------------------------------------------------------

TEST_F(OutdirSafety, SecondRunIsRefusedWithTheHoldersPid) {
  // the first run uses the two-process solver (forced to split this small mesh): its worker must
  // neither release the lock nor keep it after the run is killed. It writes no checkpoint while
  // the second one knocks: a --restart of its directory must name the holder, not the missing file.
  const fs::path d = tmp_.path() / "d", first_log = tmp_.path() / "first.log";
  const std::vector<std::string> env = {"MOLDFILL_SPLIT_MIN=100"};
  const pid_t first = spawn_moldfill({"run", case_file_.string(), "-o", d.string(), "--set", "time.end=50",
                                      "--set", "output.checkpoint_interval=40", "--threads", "2", "--quiet"},
                                     first_log, env);
  ASSERT_GT(first, 0);
  ASSERT_TRUE(started_steps(first, d)) << "the first run wrote no steps: " << read_text(first_log);
  const std::string pid_text = "pid " + std::to_string(first);
  for (const auto& extra : std::vector<std::vector<std::string>>{{}, {"--overwrite"}}) {
    EXPECT_EQ(run(d, extra), 1) << log();
    EXPECT_NE(log().find(pid_text), std::string::npos) << log();
  }
  for (const fs::path& named : {d, d / "checkpoints" / "latest", d / "checkpoints"}) {
    EXPECT_EQ(run_moldfill_logged({"run", case_file_.string(), "--restart", named.string(), "--quiet"}, log_),
              1);
    EXPECT_NE(log().find(pid_text), std::string::npos) << named << ": " << log();
  }
  // the first run's files are still there and it goes on
  const auto rows = read_lines(d / "log.csv").size();
  ASSERT_GE(rows, 4u);
  EXPECT_TRUE(wait_until([&] { return read_lines(d / "log.csv").size() > rows; }, 300));
  // killed, the lock goes with it (and with its worker)
  ASSERT_EQ(kill(first, SIGKILL), 0);
  EXPECT_EQ(wait_for_exit(first), -SIGKILL);
  EXPECT_EQ(run(d, {"--overwrite"}), 0) << log();
}

// A checkpoint copied into a plain directory (no run there before) continues in that directory,
// and the continuation holds the directory's lock like any run.
TEST_F(OutdirSafety, ARestartFromACopiedCheckpointHoldsItsDirectorysLock) {
  const fs::path d = tmp_.path() / "d", copy = tmp_.path() / "copy", first_log = tmp_.path() / "first.log";
  ASSERT_EQ(run(d), 0) << log();
  fs::create_directories(copy);
  std::size_t copied = 0;
  for (const auto& e : fs::directory_iterator(d / "checkpoints"))
    if (e.path().extension() == ".h5") fs::copy_file(e.path(), copy / e.path().filename()), ++copied;
  ASSERT_GT(copied, 0u);
  const pid_t first = spawn_moldfill({"run", case_file_.string(), "--restart", copy.string(), "--set",
                                      "time.end=50", "--set", "output.checkpoint_interval=40", "--quiet"},
                                     first_log);
  ASSERT_GT(first, 0);
  ASSERT_TRUE(started_steps(first, copy)) << "the restart wrote no steps: " << read_text(first_log);
  EXPECT_EQ(
      run_moldfill_logged(
          {"run", case_file_.string(), "--restart", copy.string(), "--set", "time.end=50", "--quiet"}, log_),
      1);
  EXPECT_NE(log().find("pid " + std::to_string(first)), std::string::npos) << log();
  ASSERT_EQ(kill(first, SIGKILL), 0);
  EXPECT_EQ(wait_for_exit(first), -SIGKILL);
}

}  // namespace
}  // namespace moldfill
