// `moldfill analyze` and `moldfill figures` on incomplete run data (docs/decisions.md, "Incomplete
// run data"): a particles.csv cut in a row or short of rows at its end and a log.csv that runs past
// summary.json (a continuation killed after the earlier run's summary) are reported with a warning
// naming the file and line, and the analysis is of the last complete output time, written into
// analysis.json; a damaged row before the end of a table is an error naming the file and line.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "../common/process_util.h"
#include "../common/test_util.h"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using namespace moldfill::test;

const std::string incomplete_run_case = small_filling_case(
    "small", "0.6", "0.6", "{interval: 0.1, fields: false, figures: true, checkpoint_interval: 0.2}");

/// The time blocks of particles.csv: (t text, byte offset just past the block's last row).
std::vector<std::pair<std::string, std::size_t>> time_blocks(const std::string& text) {
  std::vector<std::pair<std::string, std::size_t>> blocks;
  std::size_t pos = text.find('\n') + 1;  // past the header
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::string t = text.substr(pos, text.find(',', pos) - pos);
    if (blocks.empty() || blocks.back().first != t) blocks.emplace_back(t, 0);
    blocks.back().second = end + 1;
    pos = end + 1;
  }
  return blocks;
}

class IncompleteRunData : public testing::Test {
 protected:
  /// One finished run of the small case, shared by the tests (each works on a copy).
  static void SetUpTestSuite() {
    root_ = temp_dir("incomplete_run_data");
    case_file_ = root_ / "small.yaml";
    std::ofstream(case_file_) << incomplete_run_case;
    const fs::path log = root_ / "run.log";
    ASSERT_EQ(
        run_moldfill_logged({"run", case_file_.string(), "-o", (root_ / "run").string(), "--quiet"}, log), 0)
        << read_text(log);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  /// A copy of the finished run (without its lock file).
  fs::path copy_of_run(const std::string& name) {
    const fs::path d = root_ / name;
    fs::remove_all(d);
    fs::copy(root_ / "run", d, fs::copy_options::recursive);
    return d;
  }
  struct Result {
    int exit_code;
    std::string out;
  };
  Result moldfill(const std::vector<std::string>& args, const std::string& name) {
    const fs::path log = root_ / (name + ".log");
    const int rc = run_moldfill_logged(args, log);
    return {rc, read_text(log)};
  }
  static double analysis_time(const fs::path& dir) {
    return nlohmann::json::parse(read_text(dir / "analysis.json")).at("analysis_time").get<double>();
  }

  static inline fs::path root_, case_file_;
};

TEST_F(IncompleteRunData, FinishedRunIsAnalysedAtItsEndWithoutWarnings) {
  const fs::path d = copy_of_run("whole");
  const Result r = moldfill({"analyze", d.string()}, "whole");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  EXPECT_DOUBLE_EQ(analysis_time(d), 0.6);
  EXPECT_FALSE(nlohmann::json::parse(read_text(d / "analysis.json")).contains("data_warnings"));
}

TEST_F(IncompleteRunData, ParticlesCutInARowAreAnalysedAtTheLastCompleteTime) {
  const fs::path d = copy_of_run("cut_row");
  const std::string text = read_text(d / "particles.csv");
  std::size_t cut = text.size() / 2;
  while (text[cut - 1] == '\n') ++cut;  // in the middle of a row
  std::ofstream(d / "particles.csv", std::ios::binary | std::ios::trunc) << text.substr(0, cut);
  std::string expected_t;
  for (const auto& [t, end] : time_blocks(text))
    if (end <= cut) expected_t = t;
  ASSERT_FALSE(expected_t.empty());
  const Result r = moldfill({"analyze", d.string()}, "cut_row");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("particles.csv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("line "), std::string::npos) << r.out;
  EXPECT_DOUBLE_EQ(analysis_time(d), std::stod(expected_t)) << r.out;
  const auto j = nlohmann::json::parse(read_text(d / "analysis.json"));
  ASSERT_TRUE(j.contains("data_warnings")) << r.out;
  EXPECT_FALSE(j["data_warnings"].empty());
}

TEST_F(IncompleteRunData, ParticlesShortOfRowsAtTheEndAreAnalysedAtTheTimeBefore) {
  // cut at a line end: the last output time (0.6) keeps 17 of its 20 particles
  const fs::path d = copy_of_run("short_rows");
  auto lines = read_lines(d / "particles.csv");
  lines.resize(lines.size() - 3);
  {
    std::ofstream out(d / "particles.csv", std::ios::binary | std::ios::trunc);
    for (const auto& l : lines) out << l << "\n";
  }
  const Result r = moldfill({"analyze", d.string()}, "short_rows");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("particles.csv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("log.csv"), std::string::npos) << r.out;  // where the count comes from
  EXPECT_DOUBLE_EQ(analysis_time(d), 0.5) << r.out;
}

TEST_F(IncompleteRunData, DamagedRowBeforeTheEndIsAnErrorNamingFileAndLine) {
  const fs::path d = copy_of_run("damaged");
  auto lines = read_lines(d / "particles.csv");
  ASSERT_GT(lines.size(), 20u);
  lines[10] = lines[10].substr(0, lines[10].size() / 2);  // line 11 of the file
  {
    std::ofstream out(d / "particles.csv", std::ios::binary | std::ios::trunc);
    for (const auto& l : lines) out << l << "\n";
  }
  const Result r = moldfill({"analyze", d.string()}, "damaged");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("error: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("particles.csv' line 11"), std::string::npos) << r.out;
}

TEST_F(IncompleteRunData, ContinuationKilledAfterTheSummaryIsAnalysedAtTheSummarysEnd) {
  // the finished run (t = 0.6) continued to t = 5 and killed past t = 0.8: log.csv, particles.csv
  // and front.csv run past the earlier run's summary.json
  const fs::path d = copy_of_run("continued");
  const fs::path log = root_ / "continued_run.log";
  const pid_t pid =
      spawn_moldfill({"run", (d / "case.yaml").string(), "--restart", (d / "checkpoints" / "latest").string(),
                      "--set", "time.end=5", "--quiet"},
                     log);
  ASSERT_GT(pid, 0);
  const bool passed = wait_until(
      [&] {
        const auto rows = read_lines(d / "log.csv");
        return rows.size() > 1 && rows.back().find(",0.9,") != std::string::npos;
      },
      120);
  kill(pid, SIGKILL);
  wait_for_exit(pid);
  ASSERT_TRUE(passed) << read_text(log);
  const Result r = moldfill({"analyze", d.string()}, "continued");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("log.csv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("summary.json"), std::string::npos) << r.out;
  EXPECT_DOUBLE_EQ(analysis_time(d), 0.6) << r.out;
}

TEST_F(IncompleteRunData, FiguresOfCutParticlesWarnAndDrawTheCompletePart) {
  const fs::path d = copy_of_run("figures_cut");
  const std::string text = read_text(d / "particles.csv");
  std::ofstream(d / "particles.csv", std::ios::binary | std::ios::trunc) << text.substr(0, text.size() - 7);
  const Result r = moldfill({"figures", d.string()}, "figures_cut");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("particles.csv"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "figures" / "particles_by_set.png"));
}

}  // namespace
}  // namespace moldfill
