// The figures of `moldfill analyze` (figures/analysis_*.png), drawn from the typed results of
// analysis::analyze (the same numbers analysis.json holds, so the pictures and the numbers cannot
// disagree).
#pragma once

#include <string>
#include <vector>

#include "analysis/analysis.h"

namespace moldfill::figures {

/// Draws analysis_near_front.png, analysis_wall_order.png, analysis_profiles.png,
/// analysis_wall_arrivals.png, analysis_wall_contacts.png, (with a last state) analysis_shear.png and
/// (thermal runs with a frozen layer) analysis_frozen_layer.png into figdir (created);
/// runs[0] and results[0] are OUTDIR's, runs[1] and results[1] (if any) OTHER's. Returns the paths.
std::vector<std::string> draw_analysis_figures(const std::string& figdir,
                                               const std::vector<rundata::RunData>& runs,
                                               const std::vector<analysis::RunAnalysis>& results);

}  // namespace moldfill::figures
