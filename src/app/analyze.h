// `moldfill analyze OUTDIR [--compare OTHER]`: the analysis (analysis/analysis.h) of one or two
// runs, its files (analysis.json, wall_arrivals.csv) and its figures (figures/analysis_figures.h).
#pragma once

#include <optional>
#include <string>

#include "analysis/analysis.h"

namespace moldfill::app {

/// Writes OUTDIR/analysis.json, OUTDIR/wall_arrivals.csv and OUTDIR/figures/analysis_*.png (or
/// under opt.write_to; with compare: OTHER's numbers beside OUTDIR's in analysis.json "compare" and
/// overlaid in the figures). Prints the files and headline numbers; returns 0.
/// @throws std::invalid_argument when OUTDIR (or OTHER) holds no finished run or no particles.
int analyze_command(const std::string& outdir, const std::optional<std::string>& compare,
                    const analysis::Options& opt);

/// The CRC-32 (zlib) of run_dir/summary.json as 8 hex digits, "" without one: analysis.json's
/// "summary_crc32", which tells which run an analysis is of where file times cannot (a checkout
/// sets them in any order).
std::string summary_crc32(const std::string& run_dir);

}  // namespace moldfill::app
