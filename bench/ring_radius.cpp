// Benchmark: the hydrodynamic radius of a collocated ring (particles.collocation_retraction,
// docs/decisions.md "Ring radius"). Not part of ctest.
//   build/ring_radius [--alpha A1,A2,...] [--ratios 0.5,1,...] [--points 8,16,0] [--offsets N]
//                     [--motion spin|tow]
// The problem is reference (c) of tests/reference/bodyfitted (FreeFem++ body-fitted P2/P1): a disk
// of R = 0.025 turned at ω = 1 in the periodic cell [0, 1]² with both walls at rest, torque
// T_ref = −0.0078701 ± 8e-7. The ratio R / h_x is set by the mesh (nx = ny = ratio / R, so that
// h_x = h_y = R / ratio), so one reference serves every ratio. The centre is (0.5, 0.5) plus an offset
// within one element: offset 0 is the grid node itself, offsets 1..N are drawn uniformly in
// [0, h_x) × [0, h_y) from a fixed seed. The reference holds for the offsets to 5e-5 relative:
// c_torque.edp with the disk at y = 0.55 (one element of R / h_x = 0.5 off) gives −0.00786816
// against −0.00786778 at y = 0.5 (level 1); the confinement effect is even in the offset.
// Points: M = 8, 16 and 0 (the default ⌈8 R / h⌉). Alpha: the listed retractions, "d" for the key
// left out (the default). One line per solve:
//   ratio M offset dx/h dy/h alpha torque err% Reff/R active_points
// with Reff = R sqrt(T / T_ref), the radius of the disk that has the ring's torque. With
// --motion tow the disk is towed at (1, 0) instead and the drag fx is compared with the same
// reference's K_0_0 = −2.83310 ± 3e-5 (Reff column 0: the drag depends on R only logarithmically).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/case_file.h"
#include "linalg/DirectSolver.h"
#include "sim/Simulation.h"

using namespace moldfill;

namespace {

constexpr double kR = 0.025;
// reference (c), level 3 (results/c_L3.txt): torque of the spin K_2_2 and drag of the tow in x K_0_0
constexpr double kTref = -0.00787008283433231, kFref = -2.83310066195548;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> r;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');) r.push_back(t);
  return r;
}

struct Torque {
  double torque = 0;
  int m = 0, active = 0;
};

Torque solve(int n, int m, double x, double y, std::optional<double> alpha, bool tow) {
  std::string yaml = fmt::format(
      "name: ring-radius\n"
      "domain: {{length: 1, height: 1, periodic_x: true}}\n"
      "mesh: {{nx: {}, ny: {}}}\n"
      "fluid: {{model: newtonian, viscosity: 1}}\n"
      "boundaries: {{bottom: {{type: no_slip}}, top: {{type: no_slip}}}}\n"
      "particles:\n  radius: {}\n",
      n, n, kR);
  if (m > 0) yaml += fmt::format("  collocation_points: {}\n", m);
  if (alpha) yaml += fmt::format("  collocation_retraction: {:.17g}\n", *alpha);
  yaml += fmt::format(
      "  list: [{{x: {:.17g}, y: {:.17g}, motion: prescribed, velocity: [{}, 0], omega: {}}}]\n"
      "time: {{dt: 0.01, end: 0}}\noutput: {{fields: false, figures: false}}\n",
      x, y, tow ? 1 : 0, tow ? 0 : 1);
  sim::Simulation s(io::parse_case(yaml, "ring_radius"));
  s.run({});
  const auto& st = s.state();
  return {tow ? st.particles.fx[0] : st.particles.torque[0], st.particles.n_points[0],
          st.particles.n_points[0] - st.totals.dropped_points_max};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> alphas{"d"}, ratios{"0.5", "1", "1.5", "2", "3", "4"}, points{"8", "16", "0"};
    int n_offsets = 8;
    bool tow = false;
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string a = argv[i], v = argv[i + 1];
      if (a == "--alpha")
        alphas = split(v);
      else if (a == "--ratios")
        ratios = split(v);
      else if (a == "--points")
        points = split(v);
      else if (a == "--offsets")
        n_offsets = std::stoi(v);
      else if (a == "--motion")
        tow = v == "tow";
      else
        throw std::invalid_argument("unknown option " + a);
    }
    const linalg::ScopedParallelism one_process({1});
    const double ref = tow ? kFref : kTref;
    if (tow)
      std::printf("# towed disk: R = %g at velocity (1, 0), drag F_ref = %.10g (body-fitted)\n", kR, kFref);
    else
      std::printf("# ring radius: disk R = %g turned at omega = 1, T_ref = %.10g (body-fitted)\n", kR, kTref);
    std::printf("# ratio M offset dx/h dy/h alpha %s err%% Reff/R active_points\n", tow ? "fx" : "torque");
    for (const auto& rs : ratios) {
      const double ratio = std::stod(rs);
      const int n = static_cast<int>(std::lround(ratio / kR));
      const double h = 1.0 / n;
      std::mt19937_64 rng(18);
      std::vector<std::array<double, 2>> off{{0, 0}};
      for (int k = 0; k < n_offsets; ++k) {
        const double a = static_cast<double>(rng() >> 11) * 0x1.0p-53,
                     b = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        off.push_back({a, b});
      }
      for (const auto& ms : points)
        for (std::size_t k = 0; k < off.size(); ++k)
          for (const auto& as : alphas) {
            const std::optional<double> alpha =
                as == "d" ? std::nullopt : std::optional<double>(std::stod(as));
            const Torque t = solve(n, std::stoi(ms), 0.5 + off[k][0] * h, 0.5 + off[k][1] * h, alpha, tow);
            std::printf("%g %d %zu %.4f %.4f %s %.10g %.4f %.6f %d\n", ratio, t.m, k, off[k][0], off[k][1],
                        as.c_str(), t.torque, 100 * (t.torque - ref) / ref,
                        tow ? 0.0 : std::sqrt(t.torque / ref), t.active);
            std::fflush(stdout);
          }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ring_radius: %s\n", e.what());
    return 1;
  }
  return 0;
}
