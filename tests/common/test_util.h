// Helpers shared by the tests: temporary directories, files read back whole or by lines, the
// top-level keys of summary.json, a side with one boundary condition, a disk particle.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "sim/Case.h"

namespace moldfill::test {

/// An empty directory moldfill_<name>_<pid> in the system's temporary directory (one left by an
/// earlier run is removed first). It stays after the test; TempDir removes its own.
inline std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("moldfill_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A fresh directory for the running test, moldfill_<suite>_<test>_<pid>, removed afterwards.
class TempDir {
 public:
  TempDir() : path_(temp_dir(test_name())) {}
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  /// <suite>_<test> with the '/' of parameterised names replaced, so that the path is one directory.
  static std::string test_name() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    return name;
  }
  std::filesystem::path path_;
};

/// The whole file, byte for byte (empty when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// The lines of a text file without their line ends.
inline std::vector<std::string> read_lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> r;
  std::string line;
  while (std::getline(in, line)) r.push_back(line);
  return r;
}

/// A small filling case: [0, 4] × [0, 1] on 40 × 8, sets of 5 particles of R = 0.05 every 0.2 until
/// `until`, dt 0.01 to `end`, `output` the output section's flow mapping (about a second a run).
inline std::string small_filling_case(const std::string& name, const std::string& until,
                                      const std::string& end, const std::string& output) {
  return "name: " + name +
         "\ndomain: {length: 4, height: 1}\nmesh: {nx: 40, ny: 8}\nfluid: {model: newtonian, viscosity: 1}\n"
         "filling: {inlet_velocity: 1, buffer_length: 1}\nparticles:\n  radius: 0.05\n"
         "  injection: {per_set: 5, interval: 0.2, until: " +
         until + ", seed: 3, min_gap: 0.01}\ntime: {dt: 0.01, end: " + end + "}\noutput: " + output + "\n";
}

/// log.csv without its seconds column (the third): two runs of the same case compare equal.
inline std::string log_without_seconds(const std::filesystem::path& p) {
  std::istringstream in(read_text(p));
  std::string line, out;
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    out += line.substr(0, b) + line.substr(c) + "\n";
  }
  return out;
}

/// Top-level keys that every summary.json has (docs/method.md §5).
inline constexpr const char* summary_keys[] = {"program",
                                               "version",
                                               "git_commit",
                                               "case_name",
                                               "resolved_case",
                                               "steps",
                                               "simulated_time",
                                               "wall_time",
                                               "seconds_per_step",
                                               "peak_memory_bytes",
                                               "final_fluid_volume",
                                               "expected_fluid_volume",
                                               "fluid_lost",
                                               "phi_min",
                                               "phi_max",
                                               "n_particles",
                                               "area_fraction",
                                               "overlaps",
                                               "wall_penetrations",
                                               "points_outside",
                                               "dropped_points",
                                               "skipped_injections",
                                               "solver"};

/// A side of the box with one boundary condition along its whole length.
inline stokes::SideBc side(stokes::BcType t, std::array<double, 2> v = {0, 0}) {
  stokes::SideBc s;
  s.segments = {{-1e300, 1e300, t, v}};
  return s;
}

/// A particle of radius R centred at (x, y).
inline sim::ParticleSpec disk(double x, double y, double R) {
  sim::ParticleSpec p;
  p.x = x, p.y = y, p.radius = R;
  return p;
}

}  // namespace moldfill::test
