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

/// s as one word of a shell command line, for the commands moldfill prints to be pasted: as it is
/// when it holds only characters no shell reads specially, else in single quotes (a ' as '\'').
std::string shell_quoted(const std::string& s);

}  // namespace moldfill::app
