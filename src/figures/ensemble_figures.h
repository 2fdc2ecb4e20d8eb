// The figures of an ensemble (moldfill analyze --ensemble): every finding with its 95 % interval,
// both ensembles side by side, drawn from ensemble.json's content (analysis/ensemble.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace moldfill::figures {

/// dir/ensemble_findings_NN.png: a panel per finding outside arrays that varies over the seeds (its
/// seeds' values as dots, the mean as a bar, the interval as a line; the compared ensemble beside
/// it, with the paired test's Holm p-value); dir/ensemble_arrays_NN.png: a panel per array family
/// (the means and intervals by element). Returns the files written.
std::vector<std::string> draw_ensemble_figures(const std::string& dir, const nlohmann::json& ensemble);

}  // namespace moldfill::figures
