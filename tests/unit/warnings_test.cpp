// `moldfill check` on legal but unwise cases (tests/warn_cases/*.yaml): exit 0, and the warning
// announced on each file's first line (`# expect-warning: <substring>`) on stderr.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

TEST(CheckWarnings, EachUnwiseCaseWarnsAndPasses) {
  const fs::path dir = fs::path(MOLDFILL_SOURCE_DIR) / "tests" / "warn_cases";
  const fs::path err = fs::path(testing::TempDir()) / fmt::format("moldfill_warn_{}.txt", ::getpid());
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream f(e.path());
    std::string first;
    std::getline(f, first);
    const std::string tag = "# expect-warning: ";
    ASSERT_EQ(first.rfind(tag, 0), 0u) << e.path();
    const std::string expected = first.substr(tag.size());
    const std::string cmd =
        fmt::format("'{}' check '{}' > /dev/null 2> '{}'", MOLDFILL_BINARY, e.path().string(), err.string());
    EXPECT_EQ(std::system(cmd.c_str()), 0) << e.path();
    std::stringstream ss;
    ss << std::ifstream(err).rdbuf();
    EXPECT_NE(ss.str().find("warning: " + expected), std::string::npos) << e.path() << "\n" << ss.str();
    // numbers are written shortest (%g), never as the hundreds of digits of a %f
    std::size_t run = 0, longest = 0;
    for (const char c : ss.str())
      longest = std::max(longest, run = std::isdigit(static_cast<unsigned char>(c)) ? run + 1 : 0);
    EXPECT_LT(longest, 20u) << e.path() << "\n" << ss.str();
    ++n;
  }
  EXPECT_GE(n, 4);
  fs::remove(err);
}
