// Legal but unwise settings of a case: `moldfill check` (and `run`) print them on stderr.
#pragma once

#include <string>
#include <vector>

#include "sim/Case.h"

namespace moldfill::io {

/// One line per warning, naming the key, the value and why it is unwise.
std::vector<std::string> case_warnings(const sim::Case& c);

}  // namespace moldfill::io
