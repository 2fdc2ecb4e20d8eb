// Benchmark: today's moldfill against the body-fitted references of tests/reference/bodyfitted
// (references.json, FreeFem++ Taylor–Hood P2/P1; README.md there). Not part of ctest.
//   build/near_wall [--refs references.json] [--mesh NXxNY] [--wall-cell H] [--alpha A]
//                   [--points 16,8] [--lub off,on] [--cutoff C] [--sections abcd] [--shifts K]
//   default: the paper's mesh 40 x 40 (h = 0.025), uniform rows (--wall-cell: mesh.wall_cell, graded
//   rows), particles.collocation_retraction left out (the default α) unless --alpha, M = 16 (the
//   paper) and 8 (one per element crossed), lubrication off and on with cutoff 0.5, sections all
// The periodic Couette cell [0, 1]² (x periodic, bottom no-slip, top at (1, 0)), one steady
// solve per configuration, collocation points M = 16 (the paper) and 8 (one per element crossed),
// (a) and (b) without and with particles.lubrication ("lub" off / on):
//   (a) a free disk of R = 0.025 next to the bottom wall, gaps 2, 1, 0.5, 0.25, 0.1 R, and at
//       mid-height: relative errors of U and ω;
//   (b) two free disks on the compressional axis, gaps 0.5, 0.25, 0.1 R: relative velocity along
//       and across the line of centres, spins;
//   (c) a disk turned at ω = 1 at the centre, walls at rest: torque at R = h and R = 2h (the mesh
//       and its double);
//   (d) 30 free disks: the wall-stress increment (τ − 1) and the errors of the free motions.
// The top-wall stress τ is the dissipation ∫ 2 D(u):D(u) over the cell (viscosity 1, wall speed
// 1, free rings do no work), which equals the discrete solution's consistent wall load; the
// pointwise mean of ∂u/∂y on the wall is printed beside it.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "fe/Elements.h"
#include "io/case_file.h"
#include "linalg/DirectSolver.h"
#include "sim/Simulation.h"
#include "stokes/Solution.h"

using namespace moldfill;
using nlohmann::json;

namespace {

struct Disk {
  double x = 0, y = 0;
  bool free = true;
  double omega = 0;  // prescribed spin (free = false)
};

struct Result {
  std::vector<double> u, v, omega, torque;
  double tau_dissipation = 0, tau_gradient = 0;
};

int g_nx = 40, g_ny = 40;
double g_cutoff = 0.5;   // particles.lubrication.cutoff of the "lub" rows
std::string g_alpha;     // particles.collocation_retraction, "" = the default
double g_wall_cell = 0;  // mesh.wall_cell, 0 = uniform rows
std::vector<int> g_points = {16, 8};
std::vector<std::string> g_lub = {"off", "on"};
int g_shifts = 1;  // (a), (b): configurations shifted along x by k h_x / g_shifts, k < g_shifts

Result solve(int nx, int ny, int m, double radius, const std::vector<Disk>& disks, bool sheared,
             bool lubricated = false) {
  std::string yaml = fmt::format(
      "name: near-wall\n"
      "domain: {{length: 1, height: 1, periodic_x: true}}\n"
      "mesh: {{nx: {}, ny: {}{}}}\n"
      "fluid: {{model: newtonian, viscosity: 1}}\n"
      "boundaries:\n"
      "  bottom: {{type: no_slip}}\n"
      "  top: {}\n",
      nx, ny, g_wall_cell > 0 ? fmt::format(", wall_cell: {}", g_wall_cell) : "",
      sheared ? "{type: velocity, value: [1, 0]}" : "{type: no_slip}");
  if (!disks.empty())
    yaml += fmt::format(
        "particles:\n  radius: {}\n  collocation_points: {}\n{}  lubrication: {{enabled: {}, cutoff: {}}}\n"
        "  list:\n",
        radius, m, g_alpha.empty() ? "" : "  collocation_retraction: " + g_alpha + "\n",
        lubricated ? "true" : "false", g_cutoff);
  for (const Disk& d : disks)
    yaml += d.free ? fmt::format("    - {{x: {:.17g}, y: {:.17g}, motion: free}}\n", d.x, d.y)
                   : fmt::format(
                         "    - {{x: {:.17g}, y: {:.17g}, motion: prescribed, velocity: [0, 0], "
                         "omega: {:.17g}}}\n",
                         d.x, d.y, d.omega);
  yaml += "time: {dt: 0.01, end: 0}\noutput: {fields: false, figures: false}\n";
  sim::Simulation s(io::parse_case(yaml, "near_wall"));
  s.run({});
  const auto& P = s.state().particles;
  Result r;
  r.u = P.u, r.v = P.v, r.omega = P.omega, r.torque = P.torque;
  const mesh::Grid& g = s.grid();
  r.tau_dissipation = stokes::strain_rate_energy(g, s.state().flow);
  std::vector<double> xg, wg;
  fe::gauss_legendre(3, xg, wg);
  for (int i = 0; i < g.nx(); ++i)
    for (int a = 0; a < 3; ++a)
      r.tau_gradient +=
          0.5 * g.hx() * wg[a] * stokes::evaluate(g, s.state().flow, i, g.ny() - 1, xg[a], 1.0).dudy;
  return r;
}

// Relative to the reference in its own direction, as in the issue: < 0 is too slow (or reversed).
double rel(double v, double ref) { return 100 * (v - ref) / ref; }
double val(const json& q) { return q.at("value").get<double>(); }

/// Errors (%) of one quantity over the x shifts of a configuration: mean, least and largest.
struct Spread {
  double mean = 0, lo = 1e300, hi = -1e300;
  int n = 0;
  void add(double e) { mean = (mean * n + e) / (n + 1), lo = std::min(lo, e), hi = std::max(hi, e), ++n; }
  std::string str() const {
    return n == 1 ? fmt::format("{:8.1f}", mean) : fmt::format("{:6.1f} [{:5.1f},{:5.1f}]", mean, lo, hi);
  }
};

void single_disk(const json& refs) {
  std::printf(
      "\n(a) free disk next to the bottom wall, R = 0.025, mesh %d x %d, %d x shift(s) in an element\n", g_nx,
      g_ny, g_shifts);
  std::printf("%4s %4s %7s %10s %10s %10s %21s %10s %10s %21s\n", "M", "lub", "gap/R", "y", "U ref", "U",
              "err U % [range]", "w ref", "w", "err w % [range]");
  std::vector<json> cases = refs.at("single_disk_wall").get<std::vector<json>>();
  if (refs.contains("single_disk_mid")) cases.push_back(refs.at("single_disk_mid"));
  for (int m : g_points)
    for (const std::string& l : g_lub)
      for (const json& c : cases) {
        const bool lub = l == "on";
        const double R = c.at("R"), y = c.at("y"), x = c.at("x");
        const double U = val(c.at("U")), w = val(c.at("omega"));
        Spread eu, ew;
        double u_mean = 0, w_mean = 0;
        for (int k = 0; k < g_shifts; ++k) {
          const Result r = solve(g_nx, g_ny, m, R, {{x + k * (1.0 / g_nx) / g_shifts, y}}, true, lub);
          eu.add(rel(r.u[0], U)), ew.add(rel(r.omega[0], w));
          u_mean += r.u[0] / g_shifts, w_mean += r.omega[0] / g_shifts;
        }
        const double gap = c.at("gap_over_R");
        std::printf("%4d %4s %7s %10.5f %10.6f %10.6f %21s %10.6f %10.6f %21s\n", m, lub ? "on" : "off",
                    gap < 5 ? fmt::format("{:g}", gap).c_str() : "mid", y, U, u_mean, eu.str().c_str(), w,
                    w_mean, ew.str().c_str());
      }
}

void pair(const json& refs) {
  std::printf("\n(b) two free disks on the compressional axis, R = 0.025, mesh %d x %d, %d x shift(s)\n",
              g_nx, g_ny, g_shifts);
  std::printf("%4s %4s %7s %11s %11s %21s %11s %21s %10s %21s\n", "M", "lub", "gap/R", "along ref", "along",
              "err % [range]", "across ref", "err % [range]", "w ref", "err w % [range]");
  for (int m : g_points)
    for (const std::string& l : g_lub)
      for (const json& c : refs.at("pair_compressional")) {
        const bool lub = l == "on";
        const double R = c.at("R");
        const auto& d = c.at("disks");
        const double a = val(c.at("rel_along")), b = val(c.at("rel_across")), w = val(c.at("omega")[0]);
        Spread ea, eb, ew;
        double along_mean = 0;
        for (int k = 0; k < g_shifts; ++k) {
          const double dx = k * (1.0 / g_nx) / g_shifts;
          const double x0 = d[0][0], y0 = d[0][1], x1 = d[1][0], y1 = d[1][1];
          const Result r = solve(g_nx, g_ny, m, R, {{x0 + dx, y0}, {x1 + dx, y1}}, true, lub);
          const double du = r.u[1] - r.u[0], dv = r.v[1] - r.v[0];
          const double along = (du - dv) / std::sqrt(2.0), across = (du + dv) / std::sqrt(2.0);
          ea.add(rel(along, a)), eb.add(rel(across, b)), ew.add(rel(r.omega[0], w));
          along_mean += along / g_shifts;
        }
        std::printf("%4d %4s %7.3g %11.6f %11.6f %21s %11.6f %21s %10.6f %21s\n", m, lub ? "on" : "off",
                    c.at("gap_over_R").get<double>(), a, along_mean, ea.str().c_str(), b, eb.str().c_str(), w,
                    ew.str().c_str());
      }
}

void rotating(const json& refs) {
  const json& c = refs.at("rotating_disk");
  const double R = c.at("R"), T = val(c.at("torque"));
  std::printf(
      "\n(c) disk turned at omega = 1 at the centre, walls at rest, R = %g: torque ref %.7f"
      " (unbounded -4 pi R^2 = %.7f)\n",
      R, T, c.at("unbounded").get<double>());
  const double T0 = c.at("unbounded");
  std::printf("%4s %9s %7s %11s %8s %15s\n", "M", "mesh", "R/h_x", "torque", "err %", "vs unbounded %");
  for (int k : {1, 2})
    for (int m : g_points) {
      const Result r = solve(k * g_nx, k * g_ny, m, R, {{0.5, 0.5, false, 1.0}}, false);
      std::printf("%4d %4dx%-4d %7.2f %11.7f %8.2f %15.2f\n", m, k * g_nx, k * g_ny, R * k * g_nx,
                  r.torque[0], rel(r.torque[0], T), rel(r.torque[0], T0));
    }
}

void many(const json& refs) {
  const json& c = refs.at("many_disks");
  const double R = c.at("R"), inc = val(c.at("wall_stress_increment"));
  std::printf("\n(d) %zu free disks, R = %g, mesh %d x %d, %d x shift(s): wall-stress increment ref %.6f\n",
              c.at("disks").size(), R, g_nx, g_ny, g_shifts, inc);
  const Result r0 = solve(g_nx, g_ny, 8, R, {}, true);
  std::printf("     particle-free: tau (dissipation) - 1 = %.1e, tau (du/dy on the wall) - 1 = %.1e\n",
              r0.tau_dissipation - 1, r0.tau_gradient - 1);
  std::printf("%4s %12s %21s %21s %12s %12s %12s\n", "M", "tau-1 diss.", "err % [range]",
              "du/dy err % [range]", "rms dU,dV", "rms dw", "rms U-y ref");
  for (int m : g_points) {
    Spread ed, eg;
    double tau = 0, eu = 0, ew = 0, su = 0;
    int n = 0;
    for (int k = 0; k < g_shifts; ++k) {
      const double dx = k * (1.0 / g_nx) / g_shifts;
      std::vector<Disk> disks;
      for (const json& d : c.at("disks")) disks.push_back({d.at("x").get<double>() + dx, d.at("y")});
      const Result r = solve(g_nx, g_ny, m, R, disks, true);
      ed.add(rel(r.tau_dissipation - 1, inc)), eg.add(rel(r.tau_gradient - 1, inc));
      tau += (r.tau_dissipation - 1) / g_shifts;
      int i = 0;
      for (const json& d : c.at("disks")) {
        const double U = val(d.at("U")), V = val(d.at("V")), w = val(d.at("omega"));
        eu += std::pow(r.u[i] - U, 2) + std::pow(r.v[i] - V, 2);
        ew += std::pow(r.omega[i] - w, 2);
        su += std::pow(U - d.at("y").get<double>(), 2) + V * V;
        ++i, ++n;
      }
    }
    std::printf("%4d %12.6f %21s %21s %12.2e %12.2e %12.2e\n", m, tau, ed.str().c_str(), eg.str().c_str(),
                std::sqrt(eu / n), std::sqrt(ew / n), std::sqrt(su / n));
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"near_wall: moldfill against the body-fitted references"};
    std::string path = NEAR_WALL_REFERENCES, mesh = "40x40", sections = "abcd";
    app.add_option("--refs", path, "references.json");
    app.add_option("--mesh", mesh, "NXxNY");
    app.add_option("--wall-cell", g_wall_cell, "mesh.wall_cell (graded rows); 0: uniform");
    app.add_option("--alpha", g_alpha, "particles.collocation_retraction (default: the key left out)");
    app.add_option("--points", g_points, "collocation point counts")->delimiter(',');
    app.add_option("--lub", g_lub, "lubrication off,on")->delimiter(',');
    app.add_option("--cutoff", g_cutoff, "particles.lubrication.cutoff");
    app.add_option("--sections", sections, "of abcd");
    app.add_option("--shifts", g_shifts, "(a), (b): x shifts in one element (the references do not move)")
        ->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);
    if (std::sscanf(mesh.c_str(), "%dx%d", &g_nx, &g_ny) != 2) throw std::runtime_error("--mesh NXxNY");
    auto want = [&](char c) { return sections.find(c) != std::string::npos; };
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read the references " + path);
    const json refs = json::parse(in);
    const linalg::ScopedParallelism one_process({1});
    std::printf("references: %s (FreeFem++ body-fitted P2/P1); errors are (moldfill - ref) / ref\n",
                path.c_str());
    std::printf("particles.collocation_retraction: %s, mesh.wall_cell: %g\n",
                g_alpha.empty() ? "default" : g_alpha.c_str(), g_wall_cell);
    if (want('a') && refs.contains("single_disk_wall")) single_disk(refs);
    if (want('b') && refs.contains("pair_compressional")) pair(refs);
    if (want('c') && refs.contains("rotating_disk")) rotating(refs);
    if (want('d') && refs.contains("many_disks")) many(refs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "near_wall: %s\n", e.what());
    return 1;
  }
  return 0;
}
