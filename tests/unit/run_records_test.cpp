// The run records of an ensemble's seeds (analysis/run_records.h): each number taken from the
// seed's summary.json (hand-made here, with the values of a real seed), the derived ones (Picard
// iterations a step, the worst wall penetration as a fraction of R, memory in MB) computed by hand,
// missing entries shown as n/a, an unfinished seed listed with its newest checkpoint.
#include "analysis/run_records.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/test_util.h"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using namespace analysis::ensemble;
using nlohmann::json;

json run_records_summary_fixture() {
  return json::parse(R"({
    "steps": 3201, "simulated_time": 8.0, "wall_time": 3607.686901417, "threads": 2,
    "seconds_per_step": {"median": 1.1234, "max": 3.2},
    "solver": {"picard_iterations_total": 22779, "picard_iterations_max": 17},
    "peak_memory_bytes": 798228480, "n_particles": 450, "overlaps": 0,
    "wall_penetrations": 3147, "worst_wall_penetration_depth": 0.0005636309502379255,
    "dropped_points": 99, "dropped_points_max_per_step": 1,
    "phi_min": -1.7e-18, "phi_max": 1.0000000000000284, "git_commit": "bb8b826b7245",
    "resolved_case": {"particles": {"radius": 0.025}}
  })");
}

TEST(RunRecords, EveryNumberFromTheSummaryAndTheDerivedOnesByHand) {
  const json r = run_record("seed-0003", run_records_summary_fixture());
  EXPECT_TRUE(r["finished"].get<bool>());
  EXPECT_EQ(r["steps"], 3201);
  EXPECT_TRUE(r["resumed_at_step"].is_null());
  EXPECT_DOUBLE_EQ(r["wall_time_s"].get<double>(), 3607.686901417);
  EXPECT_DOUBLE_EQ(r["picard_iterations_per_step"].get<double>(), 22779.0 / 3201.0);  // 7.116
  EXPECT_DOUBLE_EQ(r["peak_memory_mb"].get<double>(), 798.22848);
  EXPECT_DOUBLE_EQ(r["worst_wall_penetration_by_radius"].get<double>(), 0.0005636309502379255 / 0.025);
  EXPECT_EQ(r["program"], "bb8b826b7245");

  const std::string md = runs_markdown("paper-carreau", {r});
  EXPECT_NE(md.find("# The runs of the ensemble paper-carreau"), std::string::npos) << md;
  EXPECT_NE(md.find("| seed-0003 | 3201 | – | 3608 | 1.12 | 7.1 | 2 | 798 | 450 | 0 | 3147 | "
                    "0.00056 (0.023 R) | 99 (1) | [-1.7e-18, 1 + 2.8e-14] | bb8b826b7245 |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("Not finished"), std::string::npos) << md;
}

TEST(RunRecords, AResumedRunAndMissingEntries) {
  json s = run_records_summary_fixture();
  s["resumed_at_step"] = 2035;
  s.erase("peak_memory_bytes");
  s["solver"].erase("picard_iterations_total");
  s["worst_wall_penetration_depth"] = 0.0;
  s["phi_max"] = 1.0;
  const json r = run_record("seed-0002", s);
  EXPECT_EQ(r["resumed_at_step"], 2035);
  EXPECT_TRUE(r["peak_memory_mb"].is_null());
  EXPECT_TRUE(r["picard_iterations_per_step"].is_null());
  const std::string md = runs_markdown("x", {r});
  EXPECT_NE(md.find("| seed-0002 | 3201 | 2035 | 3608 | 1.12 | n/a | 2 | n/a | 450 | 0 | 3147 | 0 | 99 (1) | "
                    "[-1.7e-18, 1] |"),
            std::string::npos)
      << md;
}

TEST(RunRecords, NonNumericEntriesAndAMissingRadiusAreNotNumbers) {
  json s = run_records_summary_fixture();
  s["steps"] = "3201";
  s["resolved_case"].erase("particles");
  const json r = run_record("seed-0007", s, "its analysis failed: no particles.csv");
  EXPECT_TRUE(r["steps"].is_null());
  EXPECT_TRUE(r["picard_iterations_per_step"].is_null());
  EXPECT_TRUE(r["worst_wall_penetration_by_radius"].is_null());
  const std::string md = runs_markdown("x", {r});
  EXPECT_NE(
      md.find("| seed-0007 | n/a | – | 3608 | 1.12 | n/a | 2 | 798 | 450 | 0 | 3147 | 0.00056 | 99 (1) |"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find(
          "Finished, but left out of the findings:\n\n- seed-0007: its analysis failed: no particles.csv\n"),
      std::string::npos)
      << md;
}

TEST(RunRecords, UnfinishedSeedsListedWithTheirNewestCheckpoint) {
  test::TempDir tmp;
  const fs::path run = tmp.path() / "seed-0005";
  EXPECT_FALSE(newest_checkpoint_step(run.string()).has_value());
  fs::create_directories(run / "checkpoints");
  EXPECT_FALSE(newest_checkpoint_step(run.string()).has_value());
  for (const char* f : {"checkpoint_000400.h5", "checkpoint_001127.h5", "checkpoint_.h5", "checkpoint_12x.h5",
                        "latest", "other_009999.h5", "checkpoint_002000.h5.tmp"})
    std::ofstream(run / "checkpoints" / f) << "";
  // what `--restart DIR/checkpoints/latest` would not take either: a directory, a step of 10 digits
  fs::create_directories(run / "checkpoints" / "checkpoint_009000.h5");
  std::ofstream(run / "checkpoints" / "checkpoint_1234567890.h5") << "";
  ASSERT_TRUE(newest_checkpoint_step(run.string()).has_value());
  EXPECT_EQ(*newest_checkpoint_step(run.string()), 1127);

  const std::string md = runs_markdown(
      "paper-newtonian", {unfinished_run_record("seed-0005", "not finished (no summary.json)", 1127),
                          unfinished_run_record("seed-0006", "not started", std::nullopt)});
  EXPECT_NE(md.find("(no seed has finished)"), std::string::npos) << md;
  EXPECT_NE(md.find("- seed-0005: not finished (no summary.json); the next workflow run continues it from "
                    "its newest checkpoint, step 1127\n"),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find("- seed-0006: not started; no checkpoint yet: the next workflow run starts it from step 0\n"),
      std::string::npos)
      << md;
}

}  // namespace
}  // namespace moldfill
