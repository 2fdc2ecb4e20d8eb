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
#include <string>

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

namespace {

// Runs `moldfill check CASE ARGS`; returns the exit status, fills stdout and stderr.
int check_with(const std::string& case_arg, const std::string& args, std::string& out, std::string& err) {
  const fs::path dir = fs::path(testing::TempDir());
  const fs::path o = dir / fmt::format("moldfill_check_out_{}.txt", ::getpid());
  const fs::path e = dir / fmt::format("moldfill_check_err_{}.txt", ::getpid());
  const std::string cmd =
      fmt::format("'{}' check {} {} > '{}' 2> '{}'", MOLDFILL_BINARY, case_arg, args, o.string(), e.string());
  const int status = std::system(cmd.c_str());
  std::stringstream so, se;
  so << std::ifstream(o).rdbuf();
  se << std::ifstream(e).rdbuf();
  out = so.str();
  err = se.str();
  fs::remove(o);
  fs::remove(e);
  return status;
}

}  // namespace

// README.md's quick look at a paper case ("for a quick look", the backquoted --set list after it)
// must keep the graded rows within h_x: `check` with those overrides prints them resolved and gives
// no mesh warning. The uniform mesh's old recipe (mesh.ny=20 with the paper cases' 0.005 wall rows:
// a centre row 0.164 high against h_x = 0.05) shows the check can fail.
TEST(CheckWarnings, TheReadmeQuickLookKeepsTheMeshWithinHx) {
  std::stringstream ss;
  ss << std::ifstream(fs::path(MOLDFILL_SOURCE_DIR) / "README.md").rdbuf();
  const std::string readme = ss.str();
  const std::size_t at = readme.find("for a quick look");
  ASSERT_NE(at, std::string::npos) << "README.md has no quick look";
  const std::size_t open = readme.find('`', at);
  const std::size_t close = readme.find('`', open + 1);
  ASSERT_NE(close, std::string::npos);
  const std::string recipe = readme.substr(open + 1, close - open - 1);
  ASSERT_NE(recipe.find("--set mesh.ny="), std::string::npos) << recipe;

  std::string out, err;
  ASSERT_EQ(check_with("paper-newtonian", recipe, out, err), 0) << recipe << "\n" << err;
  EXPECT_EQ(err.find("warning: mesh."), std::string::npos) << recipe << "\n" << err;
  EXPECT_NE(out.find("radius: 0.05\n"), std::string::npos) << out;
  // the overrides reach the resolved case: mesh.ny as the recipe says
  const std::size_t ny = recipe.find("mesh.ny=") + 8;
  const std::string ny_value = recipe.substr(ny, recipe.find(' ', ny) - ny);
  EXPECT_NE(out.find("ny: " + ny_value + ","), std::string::npos) << out;

  ASSERT_EQ(check_with("paper-newtonian", "--set mesh.nx=200 --set mesh.ny=20 --set particles.radius=0.05",
                       out, err),
            0)
      << err;
  EXPECT_NE(err.find("warning: mesh.wall_cell: the centre row"), std::string::npos) << err;
  EXPECT_NE(out.find("mesh: {nx: 200, ny: 20,"), std::string::npos) << out;

  // a bad override is the same error as in `run`: the key named, exit non-zero
  EXPECT_NE(check_with("paper-newtonian", "--set mesh.ny=0", out, err), 0);
  EXPECT_NE(err.find("mesh.ny"), std::string::npos) << err;
}
