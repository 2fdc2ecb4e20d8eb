// The paper's statements over seeds (`moldfill analyze --ensemble N_DIR --compare C_DIR`, the
// ensemble column of docs/paper-comparison.md, docs/method.md §8): each statement of the paper
// about the filling of a Newtonian and a Carreau–Yasuda melt decided by one test over the seeds'
// analysis.json files.
//   - A statement about one fluid: the one-sample t-test of the per-seed values against the level
//     it states (0 for a sign, ½ for a fraction of the set or a deposit overlap, the chance level of
//     the sampling, the neat fluid's shear rate), in each fluid. A row with fewer than 2 values or
//     the same value in every seed (up to rounding, stats::kRoundingSpread) is no test.
//   - A statement about shear-thinning: the paired t-test of the per-seed differences C-Y − N
//     (seed k of both fluids shares its injection and placement seeds).
// The p-values are two-sided and Holm-corrected over the tests of the table (one family: the
// statements). Verdict "agree" / "disagree" when the corrected p < α with / against the paper's
// sign, "undetermined" otherwise; "seeds to decide" is the smallest number of seeds at which the
// same test, at level α / m (m the tests of the table: the level Holm's smallest p must meet), has
// power 0.8 if the true mean and SD were the observed ones (stats::seeds_for_power).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace moldfill::analysis::statements {

/// A one-fluid statement is tested in each fluid; a statement about shear-thinning on C-Y − N.
enum class Kind { each_fluid, paired };

struct Statement {
  std::string id;       ///< the paper's statement, "1" ... "11" (docs/paper-comparison.md)
  std::string measure;  ///< what is measured
  Kind kind = Kind::each_fluid;
  /// The seed's value from its analysis.json; empty when the seed has none (a set that never
  /// arrived, a time not reached).
  std::function<std::optional<double>(const nlohmann::json&)> value;
  double level = 0;  ///< the stated level of a one-fluid statement (0 for a paired one)
  int sign = +1;     ///< the paper's direction: +1 above the level (paired: C-Y above N), -1 below
};

/// The statements tested on the seeds' own analyses (statement 8 needs the neat runs, 9 is a
/// picture).
const std::vector<Statement>& paper_statements();

/// One seed's analysis.json.
struct SeedAnalysis {
  std::string name;  ///< seed-0001
  nlohmann::json analysis;
};

/// Statement 8's levels: the γ̇ mean over the fluid of a neat run of each fluid on the same mesh
/// at the same time (empty: the fluid's row is left out).
struct NeatLevels {
  std::optional<double> newtonian, carreau_yasuda;
};

/// The table: {"alpha", "power", "n_newtonian", "n_carreau_yasuda", "tests_in_family", "rows": [...]},
/// a row per test: statement, measure, test, fluid ("N", "C-Y" or "C-Y - N"), level, paper_sign, n,
/// mean, sd, ci95, p, p_holm, verdict, seeds_to_decide (as ensemble.json's seeds_for_power_80*:
/// null no test, 0 a zero effect, -1 more than 100 000), values (per seed), and for a paired test the two
/// fluids' own n, mean, sd, ci95 over the paired seeds ("newtonian", "carreau_yasuda"). Seeds are paired by
/// name.
nlohmann::json statements_table(const std::vector<SeedAnalysis>& newtonian,
                                const std::vector<SeedAnalysis>& carreau_yasuda, const NeatLevels& neat = {},
                                double alpha = 0.05, double power = 0.8);

/// A table made by statements_table as markdown (the ensemble column of docs/paper-comparison.md):
/// a line with the seeds and the family size, then | # | measure (test) | N | C-Y | C-Y − N |
/// p (Holm) | verdict | seeds to decide |, then (when a row is paired) each paired row's per-seed
/// differences C-Y − N, a column per seed.
std::string statements_markdown(const nlohmann::json& table);

}  // namespace moldfill::analysis::statements
