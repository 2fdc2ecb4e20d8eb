// The folder order of src/ (README.md "Layout"): a module includes only modules before it, so the
// dependencies have no cycle (the run's readers, the analysis and the drawing above io).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

TEST(Layout, EveryFolderIncludesOnlyTheFoldersBeforeIt) {
  const std::vector<std::string> order = {"mesh",          "fe",       "rheology", "linalg", "particles",
                                          "concentration", "thermal",  "stokes",   "sim",    "io",
                                          "rundata",       "analysis", "figures",  "app"};
  const fs::path src = fs::path(MOLDFILL_SOURCE_DIR) / "src";
  const std::regex include(R"(^#include "([a-z]+)/)");
  int checked = 0;
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), src);
    if (std::distance(rel.begin(), rel.end()) < 2) continue;  // src/version.h.in
    const std::string folder = rel.begin()->string();
    const auto me = std::find(order.begin(), order.end(), folder);
    if (me == order.end()) {
      ADD_FAILURE() << "src/" << folder << " is not in the layout's order";
      continue;
    }
    std::ifstream in(e.path());
    std::smatch m;
    for (std::string line; std::getline(in, line);) {
      if (!std::regex_search(line, m, include) || m[1] == "moldfill")
        continue;  // moldfill/version.h: generated
      const auto it = std::find(order.begin(), order.end(), m[1].str());
      ++checked;
      EXPECT_TRUE(it != order.end() && it <= me)
          << e.path() << ": " << line << " (src/" << folder << " comes before src/" << m[1] << ")";
    }
  }
  EXPECT_GT(checked, 100);
}
