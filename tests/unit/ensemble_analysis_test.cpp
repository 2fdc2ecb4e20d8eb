// moldfill analyze --ensemble (analysis/ensemble.h, docs/method.md §8): the findings named by their
// path in analysis.json (array elements by set / slot, never by id), the aggregate over seeds with
// the unfinished ones listed, the paired test over the seeds finished in both, Holm per family; and
// the command on two tiny ensembles.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/process_util.h"
#include "../common/test_util.h"
#include "analysis/ensemble.h"
#include "analysis/statistics.h"
#include "figures/ensemble_figures.h"
#include "figures/plot.h"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using namespace analysis::ensemble;
using nlohmann::json;
using namespace moldfill::test;

TEST(EnsembleFindings, NamedByPathWithArrayElementsBySetAndSlotNeverById) {
  const json a = json::parse(R"({"a": 1, "b": {"c": 2.5, "d": "x", "e": true, "f": null},
    "bands": [{"set": 1, "wall": "bottom", "width": 0.3, "id": 7}, {"set": 2, "wall": "top", "width": 0.4}],
    "hist": [1, 2], "particles": [{"id": 9, "set": 1, "slot": 4, "dx": 0.5}],
    "compare": {"a": 5}, "shear_rate_ratio_to_compare": {"mean": 2}, "analysis_options": {"at": 4}})");
  const auto f = numeric_findings(a);
  const std::vector<std::pair<std::string, double>> expected = {{"a", 1},
                                                                {"b.c", 2.5},
                                                                {"bands[set=1,wall=bottom].width", 0.3},
                                                                {"bands[set=2,wall=top].width", 0.4},
                                                                {"hist[0]", 1},
                                                                {"hist[1]", 2},
                                                                {"particles[set=1,slot=4].dx", 0.5}};
  EXPECT_EQ(f, expected);
  EXPECT_EQ(family_of("bands[set=1,wall=bottom].width"), "bands[*].width");
  EXPECT_EQ(family_of("hist[1]"), "hist[*]");
  EXPECT_EQ(family_of("b.c"), "scalars");
}

Seed seed(const std::string& name, std::vector<std::pair<std::string, double>> f) {
  Seed s;
  s.name = name;
  s.finished = true;
  s.findings = std::move(f);
  return s;
}

Seed unfinished(const std::string& name) {
  Seed s;
  s.name = name;
  s.reason = "not finished";
  return s;
}

TEST(EnsembleFindings, AggregateListsUnfinishedSeedsAndPairsTheSeedsFinishedInBoth) {
  // x: A 1, 2, 3 (seed 4 unfinished), B 0.5, 1.8, 2.2, 9 -> differences 0.5, 0.2, 0.8 over seeds 1-3:
  // mean 0.5, sd 0.3, t = 0.5 / (0.3 / sqrt 3), p = 1 - t / sqrt(t^2 + 2) (the t CDF for 2 degrees)
  std::vector<Seed> a = {seed("seed-0001", {{"x", 1}, {"y", 5}}), seed("seed-0002", {{"x", 2}, {"y", 6}}),
                         seed("seed-0003", {{"x", 3}, {"y", 9}}), unfinished("seed-0004")};
  std::vector<Seed> b = {seed("seed-0001", {{"x", 0.5}, {"y", 5}}), seed("seed-0002", {{"x", 1.8}, {"y", 6}}),
                         seed("seed-0003", {{"x", 2.2}, {"y", 9}}), seed("seed-0004", {{"x", 9}, {"y", 1}})};
  const json e = aggregate("A", a, "B", &b);
  EXPECT_EQ(e["seeds"], json({"seed-0001", "seed-0002", "seed-0003"}));
  ASSERT_EQ(e["seeds_not_finished"].size(), 1u);
  EXPECT_EQ(e["seeds_not_finished"][0]["seed"], "seed-0004");
  const json& x = e["findings"]["x"];
  EXPECT_EQ(x["n"], 3);
  EXPECT_DOUBLE_EQ(x["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(x["sd"].get<double>(), 1.0);
  EXPECT_NEAR(x["ci95"][1].get<double>(), 2 + 4.302652730 / std::sqrt(3.0), 1e-8);
  EXPECT_EQ(e["compare"]["findings"]["x"]["n"], 4);
  EXPECT_EQ(e["paired"]["seeds_unpaired"], json({"seed-0004"}));
  const json& px = e["paired"]["findings"]["x"];
  EXPECT_EQ(px["n"], 3);
  EXPECT_NEAR(px["mean_difference"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(px["sd_difference"].get<double>(), 0.3, 1e-12);
  const double t = 0.5 / (0.3 / std::sqrt(3.0));
  EXPECT_NEAR(px["t"].get<double>(), t, 1e-9);
  const double p = 1 - t / std::sqrt(t * t + 2);
  EXPECT_NEAR(px["p"].get<double>(), p, 1e-9);
  // y: the same in both (differences 0): untestable, outside the family; x alone in "scalars"
  EXPECT_TRUE(e["paired"]["findings"]["y"]["p"].is_null());
  EXPECT_EQ(px["family"], "scalars");
  EXPECT_EQ(px["family_size"], 1);
  EXPECT_NEAR(px["p_holm"].get<double>(), p, 1e-12);
  // the seeds that would decide them, at the observed effect (mean / SD): x 2 / 1, the paired
  // x 0.5 / 0.3; y's differences have no SD to judge by
  EXPECT_EQ(x["seeds_for_power_80_vs_zero"], analysis::stats::seeds_for_power(2.0, 0.05));
  EXPECT_EQ(px["seeds_for_power_80"], analysis::stats::seeds_for_power(0.5 / 0.3, 0.05));
  EXPECT_EQ(px["seeds_for_power_80_holm"], px["seeds_for_power_80"]);  // a family of one
  EXPECT_GE(px["seeds_for_power_80"].get<int>(), 4);
  EXPECT_TRUE(e["paired"]["findings"]["y"]["seeds_for_power_80"].is_null());
}

TEST(EnsembleFindings, PerParticleFindingsPairBySetAndSlotAndHolmRunsPerFamily) {
  // the other fluid's particles in another order and with other ids (a skipped injection)
  const json a1 = json::parse(
      R"({"p": [{"id": 1, "set": 1, "slot": 0, "dx": 1.0}, {"id": 2, "set": 1, "slot": 1, "dx": 2.0}],
                                  "s": 1, "r": 10})");
  const json a2 = json::parse(
      R"({"p": [{"id": 1, "set": 1, "slot": 0, "dx": 1.2}, {"id": 2, "set": 1, "slot": 1, "dx": 2.6}],
                                  "s": 2, "r": 20})");
  const json a3 = json::parse(
      R"({"p": [{"id": 1, "set": 1, "slot": 0, "dx": 0.9}, {"id": 2, "set": 1, "slot": 1, "dx": 2.1}],
                                  "s": 3, "r": 31})");
  const json b1 = json::parse(
      R"({"p": [{"id": 4, "set": 1, "slot": 1, "dx": 2.5}, {"id": 3, "set": 1, "slot": 0, "dx": 1.5}],
                                  "s": 1.5, "r": 10.1})");
  const json b2 = json::parse(
      R"({"p": [{"id": 4, "set": 1, "slot": 1, "dx": 3.0}, {"id": 3, "set": 1, "slot": 0, "dx": 1.6}],
                                  "s": 2.4, "r": 20.3})");
  const json b3 = json::parse(
      R"({"p": [{"id": 4, "set": 1, "slot": 1, "dx": 2.7}, {"id": 3, "set": 1, "slot": 0, "dx": 1.3}],
                                  "s": 3.6, "r": 31.2})");
  std::vector<Seed> a = {seed("seed-0001", numeric_findings(a1)), seed("seed-0002", numeric_findings(a2)),
                         seed("seed-0003", numeric_findings(a3))};
  std::vector<Seed> b = {seed("seed-0001", numeric_findings(b1)), seed("seed-0002", numeric_findings(b2)),
                         seed("seed-0003", numeric_findings(b3))};
  const json e = aggregate("A", a, "B", &b);
  const json& f = e["paired"]["findings"];
  const auto check = [&](const std::string& path, std::vector<double> xa, std::vector<double> xb) -> double {
    const auto t = analysis::stats::paired_t_test(xa, xb);
    EXPECT_TRUE(f.contains(path)) << path;
    if (!f.contains(path)) return NAN;
    EXPECT_NEAR(f[path]["mean_difference"].get<double>(), t.mean_difference, 1e-12) << path;
    EXPECT_NEAR(f[path]["p"].get<double>(), t.p, 1e-12) << path;
    return t.p;
  };
  const double p0 = check("p[set=1,slot=0].dx", {1.0, 1.2, 0.9}, {1.5, 1.6, 1.3});
  const double p1 = check("p[set=1,slot=1].dx", {2.0, 2.6, 2.1}, {2.5, 3.0, 2.7});
  const double ps = check("s", {1, 2, 3}, {1.5, 2.4, 3.6});
  const double pr = check("r", {10, 20, 31}, {10.1, 20.3, 31.2});
  const auto hp = analysis::stats::holm({p0, p1});
  const auto hs = analysis::stats::holm({ps, pr});
  EXPECT_EQ(f["p[set=1,slot=0].dx"]["family"], "p[*].dx");
  EXPECT_EQ(f["p[set=1,slot=0].dx"]["family_size"], 2);
  EXPECT_NEAR(f["p[set=1,slot=0].dx"]["p_holm"].get<double>(), hp[0], 1e-12);
  EXPECT_NEAR(f["p[set=1,slot=1].dx"]["p_holm"].get<double>(), hp[1], 1e-12);
  EXPECT_NEAR(f["s"]["p_holm"].get<double>(), hs[0], 1e-12);
  EXPECT_NEAR(f["r"]["p_holm"].get<double>(), hs[1], 1e-12);
  EXPECT_EQ(f["s"]["family_size"], 2);
}

TEST(EnsembleFindings, PairedParticlesTestTheSignedMeanDifferencesOverSeedsAgainstZero) {
  // three seeds' paired displacements (this fluid minus the other, particles paired by set and slot)
  const auto pd = [](double dx, double dy, double dist, double dx1) {
    return json{{"t", 8},
                {"n_paired", 50},
                {"n_id_shifted", 1},
                {"dx_mean", dx},
                {"dy_mean", dy},
                {"distance_mean", dist},
                {"per_set", json::array({{{"set", 1}, {"n", 50}, {"dx_mean", dx1}}})}};
  };
  std::vector<Seed> per_seed = {seed("seed-0001", numeric_findings(pd(0.1, -0.02, 0.3, 0.5))),
                                seed("seed-0002", numeric_findings(pd(0.3, 0.01, 0.4, 0.7))),
                                seed("seed-0003", numeric_findings(pd(0.2, 0.04, 0.5, 0.6)))};
  const json e = paired_particles(per_seed);
  EXPECT_EQ(e["seeds"], json({"seed-0001", "seed-0002", "seed-0003"}));
  const json& f = e["findings"];
  // dx: mean 0.2, sd 0.1, t = 0.2 / (0.1 / sqrt 3) = 2 sqrt 3; two-sided p with 2 degrees of freedom,
  // F(t) = 1/2 + t / (2 sqrt(t^2 + 2)): p = 1 - 2 sqrt 3 / sqrt 14
  EXPECT_NEAR(f["dx_mean"]["mean"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(f["dx_mean"]["sd"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(f["dx_mean"]["t"].get<double>(), 2 * std::sqrt(3.0), 1e-9);
  const double p_dx = 1 - 2 * std::sqrt(3.0) / std::sqrt(14.0);
  EXPECT_NEAR(f["dx_mean"]["p"].get<double>(), p_dx, 1e-9);
  // dy: mean 0.01, sd 0.03, t = 1 / sqrt 3: p = 1 - (1 / sqrt 3) / sqrt(1/3 + 2) = 1 - 1 / sqrt 7
  const double p_dy = 1 - 1 / std::sqrt(7.0);
  EXPECT_NEAR(f["dy_mean"]["p"].get<double>(), p_dy, 1e-9);
  // Holm over the two tested scalars: p_(1) = p_dx doubled, p_(2) = max(that, p_dy)
  EXPECT_EQ(f["dx_mean"]["family_size"], 2);
  EXPECT_NEAR(f["dx_mean"]["p_holm"].get<double>(), 2 * p_dx, 1e-9);
  EXPECT_NEAR(f["dy_mean"]["p_holm"].get<double>(), std::max(2 * p_dx, p_dy), 1e-9);
  // per set: its own family of one
  EXPECT_EQ(f["per_set[set=1].dx_mean"]["family"], "per_set[*].dx_mean");
  EXPECT_EQ(f["per_set[set=1].dx_mean"]["family_size"], 1);
  // distances and counts: summarised, never tested
  EXPECT_NEAR(f["distance_mean"]["mean"].get<double>(), 0.4, 1e-12);
  EXPECT_FALSE(f["distance_mean"].contains("p"));
  EXPECT_FALSE(f["n_paired"].contains("p"));
  ASSERT_TRUE(f.contains("per_set[set=1].n"));
  EXPECT_FALSE(f["per_set[set=1].n"].contains("p"));
}

// 40 x 8, sets at t = 0, 0.2, 0.4: about a second a run
const std::string ensemble_analysis_case =
    small_filling_case("tiny-ensemble", "0.4", "0.6",
                       "{interval: 0.1, fields: false, figures: false, checkpoint_interval: 0.2}");

// Ticks are multiples of a 1-2-5 step; a range below the doubles' resolution gets its ends (a
// running sum lo + step + step ... stood still there and grew the tick list until memory ran out).
TEST(EnsembleFigures, TicksOfARangeAndOfARangeTheDoublesCannotSplit) {
  const std::vector<double> unit = figures::plot::nice_ticks(0, 1, 4);
  ASSERT_EQ(unit.size(), 6u);
  for (std::size_t k = 0; k < unit.size(); ++k) EXPECT_NEAR(unit[k], 0.2 * k, 1e-15);
  const double r = 0.025, ulp = std::nextafter(r, 1.0) - r;
  const double below = std::nextafter(r, 0.0), above = r + ulp;
  EXPECT_EQ(figures::plot::nice_ticks(below, above, 4), (std::vector<double>{below, above}));
  EXPECT_EQ(figures::plot::nice_ticks(-1e308, 1e308, 4),
            (std::vector<double>{-1e308, 1e308}));  // width overflows
  EXPECT_TRUE(figures::plot::nice_ticks(0, INFINITY, 4).empty());
}

// A finding the same in every seed up to the rounding of its mean (ten seeds of R = 0.025: SD 4e-18)
// is not drawn, as the statistics do not test it; one that varies is.
TEST(EnsembleFigures, AFindingThatVariesOnlyByRoundingIsNotDrawn) {
  const auto finding = [](const std::vector<double>& x) {
    const analysis::stats::Summary s = analysis::stats::summarize(x);
    json f = {{"n", s.n},
              {"mean", s.mean},
              {"sd", s.sd},
              {"ci95", {s.ci_low, s.ci_high}},
              {"values", json::object()}};
    for (std::size_t k = 0; k < x.size(); ++k) f["values"][fmt::format("seed-{:04d}", k + 1)] = x[k];
    return f;
  };
  const std::vector<double> radius(10, 0.025);
  ASSERT_GT(analysis::stats::summarize(radius).sd, 0);  // the rounding this test is about
  TempDir tmp;
  json e = {{"ensemble", "e"}, {"findings", {{"particle_radius", finding(radius)}}}};
  EXPECT_TRUE(figures::draw_ensemble_figures(tmp.path().string(), e).empty());
  e["findings"]["n_arrived"] = finding({20, 22, 25, 21, 23, 24, 19, 22, 26, 21});
  const std::vector<std::string> files = figures::draw_ensemble_figures(tmp.path().string(), e);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_TRUE(fs::exists(files[0]));
}

TEST(EnsembleAnalyze, TwoFluidsPairedOverTheFinishedSeedsWithTheUnfinishedListed) {
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << ensemble_analysis_case;
  const fs::path A = tmp.path() / "newtonian", B = tmp.path() / "carreau";
  ASSERT_EQ(
      run_moldfill_logged({"ensemble", cf.string(), "--seeds", "3", "-o", A.string()}, tmp.path() / "a.log"),
      0);
  ASSERT_EQ(
      run_moldfill_logged({"ensemble", cf.string(), "--seeds", "3", "-o", B.string(), "--set",
                           "fluid={model: carreau-yasuda, eta0: 1, eta_inf: 0.01, lambda: 2, n: 0.4, a: 2}"},
                          tmp.path() / "b.log"),
      0)
      << read_text(tmp.path() / "b.log");
  // seeds 1 and 2 run in both, seed 3 in neither
  for (const auto& d : {A, B})
    for (const char* s : {"seed-0001", "seed-0002"})
      ASSERT_EQ(run_moldfill_logged({"run", (d / "cases" / (std::string(s) + ".yaml")).string(), "-o",
                                     (d / s).string(), "--quiet"},
                                    tmp.path() / "run.log"),
                0)
          << read_text(tmp.path() / "run.log");
  const fs::path log = tmp.path() / "analyze.log";
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string(), "--compare", B.string()}, log), 0)
      << read_text(log);
  const std::string out = read_text(log);
  EXPECT_NE(out.find("seed-0003 is left out: not started"), std::string::npos) << out;
  const json e = json::parse(read_text(A / "ensemble.json"));
  EXPECT_EQ(e["seeds"], json({"seed-0001", "seed-0002"}));
  EXPECT_EQ(e["seeds_not_finished"][0]["seed"], "seed-0003");
  EXPECT_EQ(e["paired"]["seeds_unpaired"], json({"seed-0003"}));
  ASSERT_TRUE(e["findings"].contains("wall_order.n_near_wall.bottom"))
      << e["findings"].dump(1).substr(0, 2000);
  EXPECT_EQ(e["findings"]["wall_order.n_near_wall.bottom"]["n"], 2);
  ASSERT_TRUE(e["paired"]["findings"].contains("wall_arrivals.n_events"));
  EXPECT_EQ(e["paired"]["findings"]["wall_arrivals.n_events"]["n"], 2);
  // the particles of both fluids paired by (set, slot) per seed: every particle of each seed
  ASSERT_TRUE(e["paired_particles"]["findings"].contains("dx_mean")) << e["paired_particles"].dump(1);
  EXPECT_EQ(e["paired_particles"]["seeds"], json({"seed-0001", "seed-0002"}));
  EXPECT_EQ(e["paired_particles"]["findings"]["dx_mean"]["n"], 2);
  EXPECT_TRUE(e["paired_particles"]["findings"]["dx_mean"].contains("p"));
  for (const char* s : {"seed-0001", "seed-0002"}) {
    EXPECT_GT(e["paired_particles"]["findings"]["n_paired"]["values"][s].get<int>(), 0) << s;
    // outputs every 0.1, sets every 0.2: every first row is an injection row, every particle pairs
    EXPECT_EQ(e["paired_particles"]["findings"]["n_only_one_run"]["values"][s].get<int>(), 0) << s;
    EXPECT_EQ(e["paired_particles"]["findings"]["n_first_row_not_at_injection"]["values"][s].get<int>(), 0)
        << s;
  }
  EXPECT_TRUE(e["paired_particles"]["seeds_left_out"].empty());
  EXPECT_TRUE(e["findings"].contains("newer_in_core.slices[x0=1].rank_correlation")) << e["findings"].dump(1);
  EXPECT_TRUE(fs::exists(A / "figures" / "ensemble_findings_01.png"));
  // each seed's run record, from its summary.json (runs.md and ensemble.json's "runs")
  ASSERT_EQ(e["runs"].size(), 3u);
  const json s1 = json::parse(read_text(A / "seed-0001" / "summary.json"));
  EXPECT_EQ(e["runs"][0]["steps"], s1["steps"]);
  EXPECT_EQ(e["runs"][0]["wall_penetrations"], s1["wall_penetrations"]);
  EXPECT_FALSE(e["runs"][2]["finished"].get<bool>());
  const std::string runs_md = read_text(A / "runs.md");
  EXPECT_NE(runs_md.find("| seed-0001 | " + std::to_string(s1["steps"].get<int>()) + " | – |"),
            std::string::npos)
      << runs_md;
  EXPECT_NE(runs_md.find("- seed-0003: not started"), std::string::npos) << runs_md;
  // each seed's analysis made once: a second analyze reuses it, also where the file times say
  // otherwise (a checkout sets them in any order); another summary.json redoes it
  const fs::path aj = A / "seed-0001" / "analysis.json";
  ASSERT_TRUE(fs::exists(aj));
  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(1);
  fs::last_write_time(aj, old);
  fs::last_write_time(A / "seed-0001" / "summary.json", old + std::chrono::minutes(1));
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_EQ(fs::last_write_time(aj), old);
  std::ofstream(A / "seed-0001" / "summary.json", std::ios::app) << "\n";  // another summary.json
  fs::last_write_time(A / "seed-0001" / "summary.json", old - std::chrono::minutes(1));
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_GT(fs::last_write_time(aj), old);
  // one from before summary_crc32: redone when older than summary.json
  {
    json a1 = json::parse(read_text(aj));
    a1.erase("summary_crc32");
    std::ofstream(aj) << a1.dump(1);
  }
  fs::last_write_time(aj, old);
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_EQ(fs::last_write_time(aj), old);
  fs::last_write_time(A / "seed-0001" / "summary.json", old + std::chrono::minutes(1));
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_GT(fs::last_write_time(aj), old);
  EXPECT_TRUE(json::parse(read_text(aj)).contains("summary_crc32"));
  // a finished seed whose analysis fails is a finished run left out of the findings, with why
  std::ofstream(A / "seed-0002" / "particles.csv") << "not,a,particles,table\n1,2\n";
  fs::remove(A / "seed-0002" / "analysis.json");
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  const std::string runs_left_out = read_text(A / "runs.md");
  EXPECT_NE(runs_left_out.find("| seed-0002 | "), std::string::npos) << runs_left_out;
  EXPECT_NE(
      runs_left_out.find("Finished, but left out of the findings:\n\n- seed-0002: its analysis failed: "),
      std::string::npos)
      << runs_left_out;
  // errors: not an ensemble, other seeds
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", tmp.path().string()}, log), 1);
  EXPECT_NE(read_text(log).find("not an ensemble directory"), std::string::npos) << read_text(log);
}

// What analyze --ensemble must not average or pair: analyses made with other options (redone),
// analyses at different times, a seed directory that is not its case's run, a summary.json that is
// not a run's, --compare of the ensemble itself or of another case (refused before any seed is
// analysed).
TEST(EnsembleAnalyze, OnlyTheEnsemblesOwnRunsAnalysedAlikeAreAveragedOrPaired) {
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << ensemble_analysis_case;
  const fs::path A = tmp.path() / "newtonian";
  const fs::path log = tmp.path() / "analyze.log";
  ASSERT_EQ(run_moldfill_logged({"ensemble", cf.string(), "--seeds", "3", "-o", A.string()}, log), 0);
  for (const char* s : {"seed-0001", "seed-0002"})
    ASSERT_EQ(run_moldfill_logged({"run", (A / "cases" / (std::string(s) + ".yaml")).string(), "-o",
                                   (A / s).string(), "--quiet"},
                                  log),
              0)
        << read_text(log);
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  const auto analysis_time = [&](const char* s) {
    return json::parse(read_text(A / s / "analysis.json"))["analysis_time"].get<double>();
  };
  const double last = analysis_time("seed-0001");
  // the outputs of an earlier analysis that this one does not make are not left beside its own
  std::ofstream(A / "figures" / "ensemble_findings_09.png") << "an earlier page";
  std::ofstream(A / "statements.md") << "an earlier table";
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_FALSE(fs::exists(A / "figures" / "ensemble_findings_09.png"));
  EXPECT_TRUE(fs::exists(A / "figures" / "ensemble_findings_01.png"));
  EXPECT_FALSE(fs::exists(A / "statements.md"));
  // --at: every seed analysed again at that time (a fresh analysis of other options is not reused)
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string(), "--at", "0.2"}, log), 0)
      << read_text(log);
  EXPECT_NEAR(analysis_time("seed-0001"), 0.2, 1e-12);
  EXPECT_NEAR(analysis_time("seed-0002"), 0.2, 1e-12);
  EXPECT_NEAR(json::parse(read_text(A / "ensemble.json"))["findings"]["analysis_time"]["mean"].get<double>(),
              0.2, 1e-12);
  EXPECT_FALSE(json::parse(read_text(A / "ensemble.json"))["findings"].contains("analysis_options.at"));
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_NEAR(analysis_time("seed-0002"), last, 1e-12);
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string(), "--at", "nan"}, log), 1);
  EXPECT_NE(read_text(log).find("--at: must be a finite number >= 0, got 'nan'"), std::string::npos)
      << read_text(log);
  // two fresh analyses at different times are refused, not averaged
  {
    json a2 = json::parse(read_text(A / "seed-0002" / "analysis.json"));
    a2["analysis_time"] = 0.5;
    std::ofstream(A / "seed-0002" / "analysis.json") << a2.dump(1);
  }
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 1);
  EXPECT_NE(read_text(log).find("the seeds' analyses are at different times"), std::string::npos)
      << read_text(log);
  fs::remove(A / "seed-0002" / "analysis.json");
  // a seed directory copied into another seed's place: not that seed's run, left out with why
  fs::copy(A / "seed-0001", A / "seed-0003", fs::copy_options::recursive);
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_NE(read_text(log).find("seed-0003 is left out: its run is not of its case file"), std::string::npos)
      << read_text(log);
  EXPECT_EQ(json::parse(read_text(A / "ensemble.json"))["seeds"], json({"seed-0001", "seed-0002"}));
  // a summary.json that is no run's summary
  std::ofstream(A / "seed-0003" / "summary.json") << "{}\n";
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string()}, log), 0) << read_text(log);
  EXPECT_NE(read_text(log).find("seed-0003 is left out: its summary.json is not a run's summary"),
            std::string::npos)
      << read_text(log);
  // --compare of the ensemble itself, or of an ensemble of another case: refused before analysing
  const fs::path C = tmp.path() / "other-case";
  ASSERT_EQ(run_moldfill_logged(
                {"ensemble", cf.string(), "--seeds", "2", "-o", C.string(), "--set", "time.end=0.3"}, log),
            0)
      << read_text(log);
  fs::remove(A / "seed-0001" / "analysis.json");
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string(), "--compare", A.string()}, log), 1);
  EXPECT_NE(read_text(log).find("is the ensemble '" + A.string() + "' itself"), std::string::npos)
      << read_text(log);
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string(), "--compare", C.string()}, log), 1);
  EXPECT_NE(read_text(log).find("are ensembles of different cases (time.end is"), std::string::npos)
      << read_text(log);
  EXPECT_FALSE(fs::exists(A / "seed-0001" / "analysis.json"));  // nothing analysed
  // a directory that is not there, a number option out of its range
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", (tmp.path() / "missing").string()}, log), 1);
  EXPECT_NE(read_text(log).find("'" + (tmp.path() / "missing").string() + "' does not exist"),
            std::string::npos)
      << read_text(log);
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", A.string(), "--profile-window", "0"}, log), 1);
  EXPECT_NE(read_text(log).find("--profile-window: must be a finite number > 0, got '0'"), std::string::npos)
      << read_text(log);
}

}  // namespace
}  // namespace moldfill
