// The paper's statements over seeds (analysis/statements.h, docs/method.md §8): the one-sample and
// paired t-tests of the table against hand-computed values (for 3 seeds the Student t with 2
// degrees of freedom has the closed form F(t) = 1/2 + t / (2 sqrt(2 + t²)), so the two-sided p is
// 1 − |t| / sqrt(2 + t²)), Holm over the rows, the verdicts, the seeds that would decide a row, and
// the command on two tiny ensembles with a neat run.
#include "analysis/statements.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/process_util.h"
#include "../common/test_util.h"
#include "analysis/statistics.h"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using namespace analysis::statements;
using nlohmann::json;
using namespace moldfill::test;

/// Two-sided p of the one-sample t-test of 3 values with mean m and SD s against `level`.
double p_of_three_seeds(double m, double s, double level) {
  const double t = (m - level) / (s / std::sqrt(3.0));
  return 1 - std::abs(t) / std::sqrt(2 + t * t);
}

const json* statement_row(const json& table, const std::string& statement, const std::string& fluid,
                          const std::string& measure_start = "") {
  for (const auto& r : table["rows"])
    if (r["statement"] == statement && r["fluid"] == fluid &&
        r["measure"].get<std::string>().starts_with(measure_start))
      return &r;
  return nullptr;
}

SeedAnalysis seed_analysis(const std::string& name, const std::string& analysis) {
  return {name, json::parse(analysis)};
}

TEST(PaperStatements, OneFluidAndPairedTestsAgainstHandValuesWithHolmOverTheRows) {
  // Newtonian: statement 1 (the first set's fraction near the front at t = 3: 0.60, 0.64, 0.68
  // against 1/2), 4 (rank correlation -0.5, -0.4, -0.6: against the paper's sign), 5 (-0.8,
  // -0.6, -0.7), 2 constant (22 in every seed), 3 in one seed only, 10 the same excess 0.1 in every
  // seed (an SD from rounding only), 11's p10 (0.7, 0.8, 0.9), t = 7 not reached; Carreau-Yasuda:
  // p10 (0.3, 0.5, 0.4), t = 7 reached, and a seed without a Newtonian partner that sorts first.
  const auto n_seed = [](const char* name, double frac3, double rank, double core, bool set2, double p10) {
    return seed_analysis(
        name, fmt::format(R"({{"first_set_near_front": {{"at": [{{"t": 3, "fraction": {}, "n_near_front": 99,
      "reached": true}}, {{"t": 7, "n_near_front": 4, "reached": false}}]}},
      "wall_arrivals": {{"per_set": [{{"set": 1, "n_arrived": 22}}{}]}},
      "wall_order": {{"rank_correlation": {{"both": {}}}}}, "newer_in_core": {{"mean_rank_correlation": {}}},
      "shear_rate": {{"p10": {}, "maxima_around_particles_high_shear": {{"fraction_within_15deg_of_diagonal": 0.1,
        "chance_for_5deg_sampling": {{"fraction_within_15deg": 0}}}}}}}})",
                          frac3, set2 ? R"(, {"set": 2, "n_arrived": 5})" : "", rank, core, p10));
  };
  const auto c_seed = [](const char* name, double p10, int near7) {
    return seed_analysis(name, fmt::format(R"({{"shear_rate": {{"p10": {}}}, "first_set_near_front": {{"at": [
      {{"t": 7, "n_near_front": {}, "reached": true}}]}}}})",
                                           p10, near7));
  };
  const std::vector<SeedAnalysis> n = {n_seed("seed-0001", 0.60, -0.5, -0.8, true, 0.7),
                                       n_seed("seed-0002", 0.64, -0.4, -0.6, false, 0.8),
                                       n_seed("seed-0003", 0.68, -0.6, -0.7, false, 0.9)};
  const std::vector<SeedAnalysis> c = {c_seed("seed-0000", 9, 1), c_seed("seed-0001", 0.3, 6),
                                       c_seed("seed-0002", 0.5, 7), c_seed("seed-0003", 0.4, 9)};
  const json t = statements_table(n, c);
  EXPECT_EQ(t["n_newtonian"], 3);
  EXPECT_EQ(t["n_carreau_yasuda"], 4);

  const double p1 = p_of_three_seeds(0.64, 0.04, 0.5), p4 = p_of_three_seeds(-0.5, 0.1, 0),
               p5 = p_of_three_seeds(-0.7, 0.1, 0), p11 = p_of_three_seeds(-0.4, 0.1, 0);
  // the family: the four testable rows (2 and 10 are constant, 3 has one seed, 6 no pair, the
  // Carreau-Yasuda rows no values)
  ASSERT_EQ(t["tests_in_family"], 4);
  // Holm by hand: p5 < p4 < p11 < p1 (0.0068, 0.013, 0.020, 0.026)
  ASSERT_LT(p5, p4);
  ASSERT_LT(p4, p11);
  ASSERT_LT(p11, p1);
  const double h5 = 4 * p5, h4 = std::max(h5, 3 * p4), h11 = std::max(h4, 2 * p11), h1 = std::max(h11, p1);

  const json* r1 = statement_row(t, "1", "N");
  ASSERT_TRUE(r1);
  EXPECT_EQ((*r1)["n"], 3);
  EXPECT_NEAR((*r1)["mean"].get<double>(), 0.64, 1e-12);
  EXPECT_NEAR((*r1)["sd"].get<double>(), 0.04, 1e-12);
  // t_{0.975, 2} = 4.302653 (tables)
  EXPECT_NEAR((*r1)["ci95"][0].get<double>(), 0.64 - 4.302653 * 0.04 / std::sqrt(3.0), 1e-6);
  EXPECT_NEAR((*r1)["p"].get<double>(), p1, 1e-9);
  EXPECT_NEAR((*r1)["p_holm"].get<double>(), h1, 1e-9);
  EXPECT_EQ((*r1)["test"], "one-sample t vs 0.5");
  EXPECT_EQ((*r1)["verdict"], "agree");
  // seeds to decide at the family's level 0.05 / 4, not at 0.05: effect (0.64 - 0.5) / 0.04 = 3.5
  const int at_family = analysis::stats::seeds_for_power(3.5, 0.05 / 4),
            alone = analysis::stats::seeds_for_power(3.5, 0.05);
  ASSERT_NE(at_family, alone);
  EXPECT_EQ((*r1)["seeds_to_decide"], at_family);

  const json* r4 = statement_row(t, "4", "N", "wall order");
  ASSERT_TRUE(r4);
  EXPECT_NEAR((*r4)["p_holm"].get<double>(), h4, 1e-9);
  EXPECT_EQ((*r4)["verdict"], "disagree");  // significant, against the paper's sign

  const json* r5 = statement_row(t, "5", "N");
  ASSERT_TRUE(r5);
  EXPECT_NEAR((*r5)["p"].get<double>(), p5, 1e-9);
  EXPECT_NEAR((*r5)["p_holm"].get<double>(), h5, 1e-9);
  EXPECT_EQ((*r5)["verdict"], "agree");  // the paper's sign is negative

  // paired over the seeds of both, by name (seed-0000 left out): C-Y - N = -0.4, -0.3, -0.5
  const json* r11 = statement_row(t, "11", "C-Y - N");
  ASSERT_TRUE(r11);
  EXPECT_EQ((*r11)["n"], 3);
  EXPECT_NEAR((*r11)["mean"].get<double>(), -0.4, 1e-12);
  EXPECT_NEAR((*r11)["p"].get<double>(), p11, 1e-9);
  EXPECT_NEAR((*r11)["p_holm"].get<double>(), h11, 1e-9);
  EXPECT_EQ((*r11)["verdict"], "agree");
  EXPECT_NEAR((*r11)["newtonian"]["mean"].get<double>(), 0.8, 1e-12);
  EXPECT_NEAR((*r11)["carreau_yasuda"]["mean"].get<double>(), 0.4, 1e-12);
  EXPECT_EQ((*r11)["values"].size(), 3u);
  EXPECT_FALSE((*r11)["values"].contains("seed-0000"));

  // a constant is no test, also when rounding gives it an SD; one seed is no test; a time the
  // front had not reached is no value (the Carreau-Yasuda seeds have one: no pair)
  const json* r2 = statement_row(t, "2", "N");
  ASSERT_TRUE(r2);
  EXPECT_EQ((*r2)["verdict"], "no test: the same value in all 3 seeds");
  EXPECT_TRUE((*r2)["p"].is_null());
  EXPECT_TRUE((*r2)["seeds_to_decide"].is_null());
  const json* r10 = statement_row(t, "10", "N", "maxima");
  ASSERT_TRUE(r10);
  EXPECT_EQ((*r10)["verdict"], "no test: the same value in all 3 seeds");
  EXPECT_TRUE((*r10)["p"].is_null());
  const json* r3 = statement_row(t, "3", "N");
  ASSERT_TRUE(r3);
  EXPECT_EQ((*r3)["n"], 1);
  EXPECT_EQ((*r3)["verdict"], "undetermined (no test)");
  const json* r6 = statement_row(t, "6", "C-Y - N", "first-set");
  ASSERT_TRUE(r6);
  EXPECT_EQ((*r6)["n"], 0);
  EXPECT_EQ((*r6)["carreau_yasuda"]["n"], 0);
  const json* r1c = statement_row(t, "1", "C-Y");
  ASSERT_TRUE(r1c);
  EXPECT_EQ((*r1c)["n"], 0);

  // the markdown row of the paired test
  const std::string md = statements_markdown(t);
  EXPECT_NE(md.find("seeds with an analysis: N 3, C-Y 4; tests in the Holm family: 4"), std::string::npos)
      << md;
  EXPECT_NE(
      md.find(fmt::format("| 11 | γ̇ 10th percentile over the fluid, C-Y minus N; paired t | 0.8 [{:.3g}, "
                          "{:.3g}] (n 3) | 0.4 [",
                          0.8 - 4.302653 * 0.1 / std::sqrt(3.0), 0.8 + 4.302653 * 0.1 / std::sqrt(3.0))),
      std::string::npos)
      << md;
  EXPECT_NE(md.find(fmt::format("| {:.2g} ({:.2g}) | **agree** |", p11, h11)), std::string::npos) << md;
}

TEST(PaperStatements, NeatLevelsAreStatementEightInTheOrderOfTheStatements) {
  // statement 8 alone: γ̇ mean 3.1, 3.3, 3.2 against the neat run's 3.1: effect (3.2 - 3.1) / 0.1 = 1;
  // the only test, so at alpha 0.05 the two-sided one-sample t-test has power 0.8 from n = 10
  // (the tabulated sample size for d = 1.0)
  const std::vector<SeedAnalysis> n = {seed_analysis("seed-0001", R"({"shear_rate": {"mean": 3.1}})"),
                                       seed_analysis("seed-0002", R"({"shear_rate": {"mean": 3.3}})"),
                                       seed_analysis("seed-0003", R"({"shear_rate": {"mean": 3.2}})")};
  const json without = statements_table(n, {});
  EXPECT_EQ(statement_row(without, "8", "N"), nullptr);
  EXPECT_EQ(without["tests_in_family"], 0);
  const json t = statements_table(n, {}, NeatLevels{3.1, std::nullopt});
  const json* r8 = statement_row(t, "8", "N");
  ASSERT_TRUE(r8);
  EXPECT_EQ(statement_row(t, "8", "C-Y"), nullptr);
  EXPECT_EQ(t["tests_in_family"], 1);
  EXPECT_NEAR((*r8)["level"].get<double>(), 3.1, 1e-12);
  EXPECT_EQ((*r8)["test"], "one-sample t vs 3.1");
  EXPECT_NEAR((*r8)["p"].get<double>(), p_of_three_seeds(3.2, 0.1, 3.1), 1e-9);
  EXPECT_EQ((*r8)["verdict"], "undetermined");
  EXPECT_EQ((*r8)["seeds_to_decide"], 10);
  // rows stay in the order of the statements: 8 between 7 and 10
  std::vector<int> order;
  const json both = statements_table(n, n, NeatLevels{3.1, 3.1});
  for (const auto& r : both["rows"]) order.push_back(std::stoi(r["statement"].get<std::string>()));
  EXPECT_TRUE(std::is_sorted(order.begin(), order.end()));
}

TEST(PaperStatements, NearFrontCountsFromTheSeriesWhenTheTimeIsNotAnAtEntry) {
  const std::vector<SeedAnalysis> n = {seed_analysis(
      "a", R"({"first_set_near_front": {"at": [], "series_t_near_total": [[2.5, 40, 50], [3.0, 30, 50]]}})")};
  const json t = statements_table(n, {});
  const json* r1 = statement_row(t, "1", "N");
  ASSERT_TRUE(r1);
  EXPECT_EQ((*r1)["n"], 1);
  EXPECT_NEAR((*r1)["mean"].get<double>(), 0.6, 1e-12);  // 30 of 50
}

TEST(PaperStatements, MarkdownListsEachPairedRowsPerSeedDifferences) {
  // p10: C-Y - N = -0.4 in seed-0001, 0 in seed-0002; #6 at t = 7: +3 in seed-0002 only (seed-0001's
  // Newtonian front had not reached it); one-fluid rows get no per-seed line
  const auto seed = [](const char* name, double p10, const char* at7) {
    return seed_analysis(name, fmt::format(R"({{"shear_rate": {{"p10": {}}}, "first_set_near_front": {{"at": [
      {}]}}}})",
                                           p10, at7));
  };
  const std::vector<SeedAnalysis> n = {
      seed("seed-0001", 0.7, R"({"t": 7, "reached": false})"),
      seed("seed-0002", 0.8, R"({"t": 7, "n_near_front": 2, "reached": true})")};
  const std::vector<SeedAnalysis> c = {
      seed("seed-0001", 0.3, R"({"t": 7, "n_near_front": 4, "reached": true})"),
      seed("seed-0002", 0.8, R"({"t": 7, "n_near_front": 5, "reached": true})")};
  const std::string md = statements_markdown(statements_table(n, c));
  const std::size_t head = md.find("per-seed differences C-Y − N of the paired rows");
  ASSERT_NE(head, std::string::npos) << md;
  EXPECT_NE(md.find("| # | measure | seed-0001 | seed-0002 |\n|---|---|---|---|\n", head), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 6 | first-set particles near the front at t = 7, C-Y minus N | – | +3 |\n", head),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 11 | γ̇ 10th percentile over the fluid, C-Y minus N | -0.4 | 0 |\n", head),
            std::string::npos)
      << md;
  // a paired row without a pair (#7's measures: no values) and the one-fluid rows are left out
  EXPECT_EQ(md.find("| 7 |", head), std::string::npos) << md;
  EXPECT_EQ(md.find("| 1 |", head), std::string::npos) << md;
  // no paired values, no per-seed table
  EXPECT_EQ(statements_markdown(statements_table(n, {})).find("per-seed"), std::string::npos);
}

TEST(PaperStatementsCommand, TwoTinyEnsemblesWithANeatRun) {
  TempDir tmp;
  const fs::path cf = tmp.path() / "tiny.yaml";
  std::ofstream(cf) << small_filling_case("tiny-statements", "0.4", "0.6",
                                          "{interval: 0.1, fields: false, figures: true}");
  const fs::path N = tmp.path() / "newtonian", C = tmp.path() / "carreau", log = tmp.path() / "log";
  ASSERT_EQ(run_moldfill_logged({"ensemble", cf.string(), "--seeds", "2", "-o", N.string()}, log), 0)
      << read_text(log);
  ASSERT_EQ(
      run_moldfill_logged({"ensemble", cf.string(), "--seeds", "2", "-o", C.string(), "--set",
                           "fluid={model: carreau-yasuda, eta0: 1, eta_inf: 0.01, lambda: 2, n: 0.4, a: 2}"},
                          log),
      0)
      << read_text(log);
  for (const auto& d : {N, C})
    for (const char* s : {"seed-0001", "seed-0002"})
      ASSERT_EQ(run_moldfill_logged({"run", (d / "cases" / (std::string(s) + ".yaml")).string(), "-o",
                                     (d / s).string(), "--quiet"},
                                    log),
                0)
          << read_text(log);
  const fs::path neat = tmp.path() / "neat", coarse = tmp.path() / "neat-coarse";
  ASSERT_EQ(run_moldfill_logged(
                {"run", cf.string(), "-o", neat.string(), "--set", "particles=null", "--quiet"}, log),
            0)
      << read_text(log);

  // --neat needs both ensembles
  EXPECT_EQ(run_moldfill_logged({"analyze", "--ensemble", N.string(), "--neat", neat.string()}, log), 1);
  EXPECT_NE(read_text(log).find("add --compare OTHER_DIR"), std::string::npos) << read_text(log);

  ASSERT_EQ(run_moldfill_logged(
                {"analyze", "--ensemble", C.string(), "--compare", N.string(), "--neat", neat.string()}, log),
            0)
      << read_text(log);
  EXPECT_NE(read_text(log).find("the paper's statements over the seeds"), std::string::npos)
      << read_text(log);
  ASSERT_TRUE(fs::exists(C / "statements.md"));
  const json t = json::parse(read_text(C / "ensemble.json"))["statements"];
  EXPECT_EQ(t["n_newtonian"], 2);
  EXPECT_EQ(t["n_carreau_yasuda"], 2);
  const json* r11 = statement_row(t, "11", "C-Y - N");
  ASSERT_TRUE(r11);
  EXPECT_EQ((*r11)["n"], 2);
  // statement 8's level is the neat run's γ̇ mean, as `analyze SEED --compare NEAT` reports it
  ASSERT_EQ(run_moldfill_logged({"analyze", (N / "seed-0001").string(), "--compare", neat.string(), "-o",
                                 (tmp.path() / "one").string()},
                                log),
            0)
      << read_text(log);
  const double neat_mean =
      json::parse(read_text(tmp.path() / "one" / "analysis.json"))["compare"]["shear_rate"]["mean"]
          .get<double>();
  const json* r8 = statement_row(t, "8", "N");
  ASSERT_TRUE(r8);
  EXPECT_NEAR((*r8)["level"].get<double>(), neat_mean, 1e-12 * neat_mean);
  EXPECT_EQ(statement_row(t, "8", "C-Y"), nullptr);  // no neat Carreau-Yasuda run given
  // the fluids are told by their model, not by which ensemble is --compare
  ASSERT_EQ(run_moldfill_logged({"analyze", "--ensemble", N.string(), "--compare", C.string(), "--neat",
                                 neat.string(), "-o", (tmp.path() / "swapped").string()},
                                log),
            0)
      << read_text(log);
  EXPECT_EQ(json::parse(read_text(tmp.path() / "swapped" / "ensemble.json"))["statements"]["rows"],
            t["rows"]);

  // refused: no such run, another fluid model, two of one fluid, another mesh, a run with particles;
  // and --neat of one run
  ASSERT_EQ(run_moldfill_logged({"run", cf.string(), "-o", coarse.string(), "--set", "particles=null",
                                 "--set", "mesh.nx=20", "--quiet"},
                                log),
            0)
      << read_text(log);
  const fs::path cross = tmp.path() / "cross";
  fs::create_directories(cross);
  std::ofstream(cross / "case.yaml") << "fluid: {model: cross, eta0: 1, eta_inf: 0, lambda: 1, n: 0.5}\n";
  std::ofstream(cross / "summary.json") << "{}\n";
  // a seed's analysis to be made again: the refusals checked before any seed is analysed print no
  // "analysing" (the last one, which needs the seeds' time, comes after)
  fs::remove(N / "seed-0001" / "analysis.json");
  struct Refusal {
    std::vector<std::string> neat;
    std::string message;
    bool before_the_seeds;
  };
  const std::vector<Refusal> refused = {
      {{(tmp.path() / "nowhere").string()}, "is not a finished run's output directory (no case.yaml)", true},
      {{cross.string()}, "is a run of fluid model 'cross'", true},
      {{neat.string(), neat.string()}, "two neat runs of newtonian", true},
      {{coarse.string()}, "(mesh.nx is 40 in the ensemble, 20 in the neat run)", true},
      {{(N / "seed-0001").string()}, "has particles: a neat run has none", false}};
  for (const auto& r : refused) {
    std::vector<std::string> args = {
        "analyze", "--ensemble", C.string(), "--compare", N.string(), "-o", (tmp.path() / "bad").string()};
    for (const auto& d : r.neat) args.insert(args.end(), {"--neat", d});
    EXPECT_EQ(run_moldfill_logged(args, log), 1) << r.message;
    const std::string out = read_text(log);
    EXPECT_NE(out.find(r.message), std::string::npos) << out;
    if (r.before_the_seeds) {
      EXPECT_EQ(out.find("analysing"), std::string::npos) << out;
    }
  }
  EXPECT_EQ(run_moldfill_logged({"analyze", (N / "seed-0001").string(), "--neat", neat.string()}, log), 1);
  EXPECT_NE(read_text(log).find("--neat belongs to --ensemble DIR --compare OTHER_DIR"), std::string::npos)
      << read_text(log);
}

// docs/paper-comparison.md embeds the statements tables the program wrote last; each copy between
// a pair of markers must be the file its begin marker names, line for line
// (docs/runs/ensembles/embed-statements.sh renews them).
TEST(PaperComparison, EmbedsTheCurrentStatementsTables) {
  const fs::path root(MOLDFILL_SOURCE_DIR);
  const std::string doc = read_text(root / "docs" / "paper-comparison.md");
  const std::string begins = "\n<!-- statements.md begins: ", as_written = ", as written -->\n",
                    ends = "\n<!-- statements.md ends -->";
  const auto trimmed = [](std::string s) {
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  };
  int n = 0;
  for (std::size_t a = doc.find(begins); a != std::string::npos; a = doc.find(begins, a + 1), ++n) {
    const std::size_t name_at = a + begins.size(), name_end = doc.find(as_written, name_at);
    ASSERT_NE(name_end, std::string::npos) << "a begin marker without ', as written -->'";
    const std::string name = doc.substr(name_at, name_end - name_at);
    const std::size_t from = name_end + as_written.size(), b = doc.find(ends, name_at);
    ASSERT_NE(b, std::string::npos) << name << ": no end marker";
    ASSERT_LT(b, doc.find(begins, name_at)) << name << ": the next begin marker comes before this one's end";
    ASSERT_TRUE(fs::exists(root / name)) << name;
    const std::string current = trimmed(read_text(root / name));
    EXPECT_FALSE(current.empty()) << name;
    EXPECT_EQ(trimmed(doc.substr(from, b + 1 - from)), current)
        << "docs/paper-comparison.md embeds another table than " << name
        << ": run docs/runs/ensembles/embed-statements.sh";
  }
  EXPECT_GE(n, 1) << "docs/paper-comparison.md has no statements.md markers";
}

}  // namespace
}  // namespace moldfill
