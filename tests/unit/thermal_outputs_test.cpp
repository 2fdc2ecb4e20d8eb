// Thermal runs' outputs (docs/method.md §5, §7): the temperature columns of probes.csv and
// particles.csv, θ in the fields and the checkpoints, the energy identity in summary.json, and a
// restart that reproduces the uninterrupted run byte for byte; the temperature figure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../common/process_util.h"
#include "../common/test_util.h"

namespace moldfill {
namespace {

namespace fs = std::filesystem;
using namespace moldfill::test;

// a small non-isothermal filling with particles, the exponential shift, viscous heating and a frozen
// layer
const char* thermal_case = R"(name: tiny-thermal
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 8}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
particles:
  radius: 0.05
  injection: {per_set: 5, interval: 0.2, until: 0.6, seed: 3, min_gap: 0.01}
thermal: {peclet: 50, brinkman: 0.5, shift: {model: exponential, b: 2}, particles: {conductivity: 3, capacity: 0.5},
          no_flow: {temperature: 0.3, viscosity_ratio: 100}, stations: [1.1, 1.5, 3]}
time: {dt: 0.01, end: 0.6}
output: {interval: 0.1, fields: true, figures: true, checkpoint_interval: 0.2, probes: [[2, 0.5], [1.5, 0.2]],
         lines: [{from: [3, 0], to: [3, 1], n: 5}]}
)";

TEST(ThermalOutputs, ColumnsFieldsSummaryAndByteExactRestart) {
  const fs::path root = temp_dir("thermal_outputs");
  const fs::path case_file = root / "tiny.yaml", ref = root / "reference", re = root / "restarted";
  std::ofstream(case_file) << thermal_case;
  const fs::path log = root / "run.log";
  ASSERT_EQ(run_moldfill_logged({"run", case_file.string(), "-o", ref.string(), "--quiet"}, log), 0)
      << read_text(log);
  // the temperature columns at the end of the fixed tables
  const auto probes = read_lines(ref / "probes.csv");
  EXPECT_EQ(probes[0], "t,probe,x,y,u,v,p,phi,shear_rate,viscosity,temperature");
  const auto particles = read_lines(ref / "particles.csv");
  EXPECT_EQ(particles[0], "t,id,set,x,y,u,v,omega,theta,fx,fy,torque,temperature");
  // a particle in the buffer zone at t = 0 sits in the melt at θ = 1
  ASSERT_GT(particles.size(), 1u);
  EXPECT_EQ(particles[1].substr(particles[1].rfind(',') + 1), "1");
  // frozen.csv: 3 stations at each of the 7 output times; none covered by the melt at t = 0 (the fill
  // ends at the buffer zone, x = 1); a skin at x = 1.1 (wetted from t ≈ 0.1) by the end, with heat
  // flowing into the walls
  const auto frozen = read_lines(ref / "frozen.csv");
  EXPECT_EQ(frozen[0],
            "t,x,frozen_bottom,frozen_top,bulk_temperature,wall_heat_flux_bottom,wall_heat_flux_top");
  ASSERT_EQ(frozen.size(), 1u + 7 * 3);
  EXPECT_EQ(frozen[1], "0,1.1,nan,nan,nan,0,0");
  {
    std::istringstream last(frozen[frozen.size() - 3]);  // t = 0.6, x = 1.1
    std::string f[7];
    for (auto& v : f) std::getline(last, v, ',');
    EXPECT_EQ(f[0], "0.6");
    EXPECT_GT(std::stod(f[2]), 0.005) << frozen[frozen.size() - 3];
    EXPECT_GT(std::stod(f[3]), 0.005);
    EXPECT_LT(std::stod(f[2]), 0.5);
    EXPECT_GT(std::stod(f[4]), 0.3);
    EXPECT_LT(std::stod(f[4]), 1.0);
    EXPECT_GT(std::stod(f[5]), 0) << "the mold takes heat";
  }
  // θ in the fields
  bool found = false;
  for (const auto& e : fs::directory_iterator(ref / "fields"))
    found |= read_text(e.path()).find("Name=\"temperature\"") != std::string::npos;
  EXPECT_TRUE(found);
  // the temperature map of the last output time
  EXPECT_TRUE(fs::exists(ref / "figures" / "temperature.png"));
  EXPECT_GT(fs::file_size(ref / "figures" / "temperature.png"), 10000u);
  // the energy identity
  const auto s = nlohmann::json::parse(read_text(ref / "summary.json"));
  ASSERT_TRUE(s.contains("energy"));
  const auto& E = s["energy"];
  EXPECT_GT(E["viscous_heating"].get<double>(), 0);
  EXPECT_LT(E["diffused"].get<double>(), 0);  // the cold mold walls take heat
  EXPECT_LT(std::abs(E["identity_error"].get<double>()), 1e-12);
  EXPECT_GE(s["theta_min"].get<double>(), -1e-9);
  // restart from t = 0.2: the same tables and the same state at t = 0.4, byte for byte
  fs::copy(ref, re, fs::copy_options::recursive);
  ASSERT_EQ(run_moldfill_logged({"run", case_file.string(), "--restart",
                                 (re / "checkpoints" / "checkpoint_000020.h5").string(), "--quiet"},
                                log),
            0)
      << read_text(log);
  for (const char* f : {"particles.csv", "front.csv", "probes.csv", "frozen.csv"})
    EXPECT_TRUE(read_text(ref / f) == read_text(re / f)) << f;
  EXPECT_EQ(log_without_seconds(ref / "log.csv"), log_without_seconds(re / "log.csv"));
  EXPECT_TRUE(read_text(ref / "checkpoints" / "checkpoint_000040.h5") ==
              read_text(re / "checkpoints" / "checkpoint_000040.h5"));
  const auto s2 = nlohmann::json::parse(read_text(re / "summary.json"));
  for (const char* k : {"advected", "diffused", "viscous_heating", "capacity_change", "final"})
    EXPECT_EQ(s2["energy"][k], E[k]) << k;
  fs::remove_all(root);
}

}  // namespace
}  // namespace moldfill
