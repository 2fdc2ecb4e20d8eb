// `moldfill run` end to end on a short coarse filling with two particle sets: every output of
// docs/method.md §5 exists and passes a schema check (columns, row counts, times, one state per output row).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../common/test_util.h"

namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> read_csv(const fs::path& p, std::string& header) {
  std::ifstream f(p);
  std::getline(f, header);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(EndToEnd, ShortFillingWithTwoSetsWritesEveryOutput) {
  const fs::path dir = fs::path(testing::TempDir()) / fmt::format("moldfill_e2e_{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path yaml = dir / "e2e.yaml";
  std::ofstream(yaml) << R"(name: e2e
domain: {length: 3, height: 1}
mesh: {nx: 60, ny: 20}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 0.6}
particles:
  radius: 0.05
  injection: {per_set: 4, interval: 0.5, until: 0.5, seed: 3, min_gap: 0.01}
time: {dt: 0.01, end: 1}
output: {interval: 0.25, probes: [[1.5, 0.5]], lines: [{from: [1, 0], to: [1, 1], n: 5}]}
)";
  const fs::path out = dir / "out";
  const std::string cmd = fmt::format("'{}' run '{}' -o '{}' --quiet > '{}' 2>&1", MOLDFILL_BINARY,
                                      yaml.string(), out.string(), (dir / "log.txt").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(dir / "log.txt").rdbuf();

  const std::vector<double> times{0, 0.25, 0.5, 0.75, 1.0};
  std::string h;
  // particles.csv: 4 particles before the second set, 8 from t = 0.5 (injected at the start of that step)
  const auto prows = read_csv(out / "particles.csv", h);
  EXPECT_EQ(h, "t,id,set,x,y,u,v,omega,theta,fx,fy,torque");
  std::map<double, int> per_time;
  std::set<int> sets;
  for (const auto& r : prows) {
    ASSERT_EQ(r.size(), 12u);
    per_time[std::stod(r[0])]++;
    sets.insert(std::stoi(r[2]));
    const double x = std::stod(r[3]), y = std::stod(r[4]);
    EXPECT_TRUE(x > 0 && x < 3 && y > 0 && y < 1);
    EXPECT_EQ(std::stod(r[9]), 0.0);  // free particles: zero load by construction
  }
  ASSERT_EQ(per_time.size(), times.size());
  for (double t : times) EXPECT_EQ(per_time[t], t < 0.5 ? 4 : 8) << "t = " << t;
  EXPECT_EQ(sets, (std::set<int>{1, 2}));
  // front.csv: one row per output time
  const auto frows = read_csv(out / "front.csv", h);
  EXPECT_EQ(h, "t,fluid_volume,front_x_center,front_x_wall");
  ASSERT_EQ(frows.size(), times.size());
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(std::stod(frows[k][0]), times[k], 1e-12);
  // log.csv: one row per step 0..100 (the last is the final output's solve)
  const auto lrows = read_csv(out / "log.csv", h);
  EXPECT_EQ(
      h,
      "step,t,seconds,picard_iterations,n_particles,overlaps,wall_penetrations,points_outside,dropped_points,"
      "skipped_injections");
  ASSERT_EQ(lrows.size(), 101u);
  for (std::size_t k = 0; k < lrows.size(); ++k) {
    ASSERT_EQ(lrows[k].size(), 10u);
    EXPECT_EQ(std::stoi(lrows[k][0]), static_cast<int>(k));
    EXPECT_EQ(std::stoi(lrows[k][4]), k < 50 ? 4 : 8);
  }
  // probes.csv: (1 point + 5 line points) per output time
  const auto qrows = read_csv(out / "probes.csv", h);
  EXPECT_EQ(h, "t,probe,x,y,u,v,p,phi,shear_rate,viscosity");
  EXPECT_EQ(qrows.size(), 6 * times.size());
  EXPECT_EQ(qrows[1][1], "l0:0");
  // summary.json: the volume identity and the counts
  std::ifstream sj(out / "summary.json");
  const auto s = nlohmann::json::parse(sj);
  for (const char* key : moldfill::test::summary_keys) EXPECT_TRUE(s.contains(key)) << key;
  const double V = s["final_fluid_volume"], Ve = s["expected_fluid_volume"], lost = s["fluid_lost"];
  EXPECT_NEAR(V, Ve - lost, 1e-10 * Ve);
  EXPECT_EQ(s["n_particles"], 8);
  // ParaView series and figures
  int n_vtu = 0, n_vtp = 0;
  for (const auto& e : fs::directory_iterator(out / "fields")) n_vtu += e.path().extension() == ".vtu";
  for (const auto& e : fs::directory_iterator(out / "particles")) n_vtp += e.path().extension() == ".vtp";
  EXPECT_EQ(n_vtu, 5);
  EXPECT_EQ(n_vtp, 5);
  for (const char* png : {"particles_by_set.png", "trajectories_set1.png", "shear_rate.png", "front.png"}) {
    ASSERT_TRUE(fs::exists(out / "figures" / png)) << png;
    EXPECT_GT(fs::file_size(out / "figures" / png), 10000u) << png;
  }
  fs::remove_all(dir);
}
