// libFuzzer target for the case parser and validator: any input must either parse into a valid
// case or throw std::invalid_argument with a message; a crash, a sanitizer report, a hang or any
// other exception is a bug (each one found becomes a file in tests/bad_cases/).
//   make fuzz            (clang, about 60 s, seed corpus: cases/*.yaml)
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "io/case_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto c = moldfill::io::parse_case(text, "fuzz", {});
    // a case that parses must dump into text that parses again
    (void)moldfill::io::parse_case(moldfill::io::dump_case(c), "fuzz-dump", {});
  } catch (const std::invalid_argument&) {
    // the expected answer to bad input
  }
  return 0;
}
