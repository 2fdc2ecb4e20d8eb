// `moldfill analyze --ensemble DIR [--compare OTHER_DIR]` (docs/method.md §8): each seed's analysis
// (made when its analysis.json is missing or older than its summary.json), the ensemble's findings
// (analysis/ensemble.h) in DIR/ensemble.json and DIR/figures/ensemble_*.png; with a Newtonian and a
// Carreau–Yasuda ensemble, the paper's statements over the seeds (analysis/statements.h) in
// ensemble.json's "statements" and DIR/statements.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis.h"

namespace moldfill::app {

/// opt: the options of each seed's analysis (opt.write_to: where ensemble.json and the figures go,
/// default DIR). Seeds that did not finish are listed (printed and in ensemble.json) and left out.
/// neat: output directories of neat runs (no particles) of the ensembles' fluids on their mesh,
/// matched to the fluid by their fluid.model: statement 8's levels (their γ̇ mean at the seeds'
/// analysis time).
/// @throws std::invalid_argument when DIR (or OTHER_DIR) is not an ensemble directory, when the two
///         ensembles' seeds differ, when no seed of DIR has finished, or when a neat run is not one
///         (particles, another mesh or fluid, another end time; --neat without --compare).
int ensemble_analyze_command(const std::string& dir, const std::optional<std::string>& compare,
                             const analysis::Options& opt, const std::vector<std::string>& neat = {});

}  // namespace moldfill::app
