// `moldfill analyze --ensemble DIR [--compare OTHER_DIR]` (docs/method.md §8): each seed's analysis
// (made when its analysis.json is missing or older than its summary.json), the ensemble's findings
// (analysis/ensemble.h) in DIR/ensemble.json and DIR/figures/ensemble_*.png.
#pragma once

#include <optional>
#include <string>

#include "analysis/analysis.h"

namespace moldfill::app {

/// opt: the options of each seed's analysis (opt.write_to: where ensemble.json and the figures go,
/// default DIR). Seeds that did not finish are listed (printed and in ensemble.json) and left out.
/// @throws std::invalid_argument when DIR (or OTHER_DIR) is not an ensemble directory, when the two
///         ensembles' seeds differ, or when no seed of DIR has finished.
int ensemble_analyze_command(const std::string& dir, const std::optional<std::string>& compare,
                             const analysis::Options& opt);

}  // namespace moldfill::app
