// The findings of an ensemble (`moldfill analyze --ensemble DIR [--compare OTHER_DIR]`,
// docs/method.md §8): every numeric finding of the seeds' analysis.json, named by its path in the
// JSON, over the seeds: n, mean, SD and the 95 % Student-t interval; with a second ensemble (the
// same seeds, another fluid) the paired differences per seed, the paired t-test and Holm's
// correction. Generic over analysis.json: a finding added to `analyze` appears here unchanged.
//
// Paths: object keys joined by '.', array elements by [i], except elements that are objects with
// one or more of the key fields (set, slot, wall, x, x0, t): those are named by them, [set=2,wall=bottom],
// so that a finding of set 2 is paired with set 2's (a per-particle finding by set and slot in the
// injection pattern). "id" is never a key: a skipped injection shifts every later id. The key fields
// and ids are labels, not findings; booleans, strings and nulls are not findings either.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace moldfill::analysis::ensemble {

/// The fields that name an array element that is an object, in this order.
inline const std::vector<std::string> element_key_fields = {"set", "slot", "wall", "x", "x0", "t"};

/// Every numeric finding of one analysis.json (its "compare" part aside), path and value, in
/// document order.
std::vector<std::pair<std::string, double>> numeric_findings(const nlohmann::json& analysis);

/// The Holm family of a finding: its path with every array element's name replaced by [*]
/// ("wall_order.bands[*].width"); the findings outside arrays form one family, "scalars".
std::string family_of(const std::string& path);

/// One seed of an ensemble: finished (analysed) or not, and why.
struct Seed {
  std::string name;  ///< seed-0001
  bool finished = false;
  std::string reason;  ///< why not finished (empty when it is)
  std::vector<std::pair<std::string, double>> findings;
};

/// The aggregate of an ensemble (and, with other, of the pair): ensemble.json's content.
/// Seeds that did not finish are listed and left out; only seeds finished in both ensembles are
/// paired (the others are listed as unpaired).
nlohmann::json aggregate(const std::string& dir, const std::vector<Seed>& seeds,
                         const std::string& other_dir = {}, const std::vector<Seed>* other = nullptr);

/// ensemble.json's "paired_particles": per_seed[k].findings are seed k's particle-by-particle
/// differences between the two fluids (paired_displacement's numbers, particles paired by set and
/// slot); over the seeds, each finding's n, mean difference, SD, 95 % interval, the one-sample
/// t-test of a zero mean and Holm's correction per family.
nlohmann::json paired_particles(const std::vector<Seed>& per_seed);

}  // namespace moldfill::analysis::ensemble
