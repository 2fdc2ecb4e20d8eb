// `moldfill run`: one simulation of a resolved case.
#pragma once

#include <optional>
#include <string>

#include "sim/Case.h"

namespace moldfill::app {

struct RunOptions {
  std::string outdir;  ///< default (set by main): out/<case name>
  int threads = 2;     ///< cap on the total thread count (docs/method.md §2)
  bool overwrite = false;
  bool quiet = false;
  std::optional<std::string> restart;  ///< checkpoint file to continue from
};

/// Runs the case; returns the process exit code.
int run_case(sim::Case c, const RunOptions& options);

}  // namespace moldfill::app
