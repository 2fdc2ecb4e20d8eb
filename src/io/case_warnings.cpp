#include "io/case_warnings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mesh/Grid.h"
#include "particles/geometry.h"
#include "particles/retraction.h"
#include "stokes/RigidRings.h"

namespace moldfill::io {

std::vector<std::string> case_warnings(const sim::Case& c) {
  std::vector<std::string> w;
  // graded rows: the ring's resolution is that of the core rows (the largest), not the wall row's
  // (row_sizes: the rows' numbers without building the grid, whatever ny is)
  const mesh::RowSizes g = mesh::row_sizes(c.ny, c.height, c.wall_cell);
  const bool graded = g.ratio != 1;
  const double hx = c.length / c.nx, he = std::min(hx, g.hy_max);
  // graded rows: the core no coarser than h_x, every row within the aspect ratio Q2/P1disc keeps stable
  if (graded && g.hy_max > hx * (1 + 1e-9)) {
    // the smallest ny that brings the centre row down to h_x with this wall row (the centre row
    // shrinks as rows are added: bisection; at ny = height / wall_cell the rows are uniform, < h_x)
    auto coarse = [&](long n) {
      return mesh::row_sizes(static_cast<int>(n), c.height, c.wall_cell).hy_max > hx;
    };
    // (at most the largest int, a guard: mesh.wall_cell >= domain.height x 1e-9 keeps it below)
    const double uniform_ny =
        std::min(std::floor(c.height / *c.wall_cell), static_cast<double>(std::numeric_limits<int>::max()));
    long lo = c.ny, hi = std::max<long>(lo + 1, static_cast<long>(uniform_ny));
    while (hi - lo > 1) (coarse((lo + hi) / 2) ? lo : hi) = (lo + hi) / 2;
    const long ny = hi;
    // rows no finer than the wall row: with wall_cell > h_x no mesh.ny brings the core within h_x
    const std::string cure = coarse(ny) ? fmt::format(
                                              "no mesh.ny does with mesh.wall_cell = {:.4g} > h_x; make "
                                              "the wall row finer than h_x",
                                              *c.wall_cell)
                                        : fmt::format("mesh.ny = {} keeps it within h_x", ny);
    w.push_back(
        fmt::format("mesh.wall_cell: the centre row ({:.4g} high) is coarser than h_x = domain.length / "
                    "mesh.nx = {:.4g}: graded rows take resolution from the core; {}",
                    g.hy_max, hx, cure));
  }
  if (graded) {
    const double thin = hx / g.hy_min, tall = g.hy_max / hx;
    if (std::max(thin, tall) > mesh::kStableRowAspectRatio * (1 + 1e-9))
      w.push_back(fmt::format(
          "mesh.wall_cell: rows of aspect ratio {:.3g} ({}) exceed {:g}, beyond which the Q2/P1disc "
          "pressure loses accuracy (docs/decisions.md \"Graded rows\"); {}",
          std::max(thin, tall), thin >= tall ? "h_x / wall row" : "centre row / h_x",
          mesh::kStableRowAspectRatio,
          thin >= tall ? fmt::format("use a wall_cell of at least h_x / {:g} = {:.4g}",
                                     mesh::kStableRowAspectRatio, hx / mesh::kStableRowAspectRatio)
                       : std::string("use more rows (mesh.ny)")));
  }
  const auto& p = c.particles;
  std::vector<double> radii;
  if (p.injection || p.random) radii.push_back(p.radius);
  for (const auto& s : p.list) radii.push_back(s.radius.value_or(p.radius));
  for (double R : radii) {
    if (R < he) {
      w.push_back(
          fmt::format("particles.radius: {} is under one element ({:.6g}): the ring is not resolved", R, he));
      break;
    }
  }
  for (double R : radii) {
    const double crossed = 2 * std::numbers::pi * R / he;  // elements along the ring, about
    if (p.collocation_points && *p.collocation_points < crossed) {
      w.push_back(
          fmt::format("particles.collocation_points: {} is fewer than the about {:g} elements a ring of "
                      "radius {} crosses: fluid can leak through the ring",
                      *p.collocation_points, std::ceil(crossed), R));
      break;
    }
  }
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  for (double R : radii) {
    const int m = p.collocation_points.value_or(0);
    if (m <= 0) break;
    const mesh::Grid grid(c.nx, c.ny, c.length, c.height, c.periodic_x, c.wall_cell);
    const double alpha = particles::collocation_alpha(p.collocation_retraction, R, hx, m);
    if (const int kept = stokes::points_kept_alone(grid, particles::Circle{R}, m, alpha);
        kept >= 0 && kept < m) {
      w.push_back(
          fmt::format("particles.collocation_points: {} points on a ring of radius {} are more than the "
                      "velocity of {:.6g}-wide elements can hold apart; the rank rule drops up to {} of them "
                      "at every step: use fewer points or a finer mesh",
                      m, R, he, m - kept));
      break;
    }
  }
  auto gap_warning = [&](const char* key, double gap) {
    if (gap < he)
      w.push_back(
          fmt::format("{}: {} is under one element ({:.6g}): particles start closer than the mesh resolves",
                      key, gap, he));
  };
  if (p.injection) gap_warning("particles.injection.min_gap", p.injection->min_gap);
  if (p.random) gap_warning("particles.random.min_gap", p.random->min_gap);
  if (c.thermal && c.time.end > 0) {
    // the thermal boundary layer at the walls by the end of the run: δ ~ sqrt(t/Pe)
    const double delta = std::sqrt(c.time.end / c.thermal->peclet);
    if (g.hy_min > 0.5 * delta)
      w.push_back(fmt::format(
          "thermal.peclet: the thermal boundary layer expected by t = time.end = {:g} is about sqrt(t / Pe) "
          "= "
          "{:.4g} thick, under two wall rows ({:.4g} high): the wall heat flux is not resolved; use "
          "mesh.wall_cell <= {:.4g} (or more rows)",
          c.time.end, delta, g.hy_min, 0.5 * delta));
  }
  if (c.filling && c.time.end > 0) {
    const double cfl = c.filling->inlet_velocity * c.time.dt / hx;
    if (cfl > 0.4)
      w.push_back(
          fmt::format("time.dt: {} gives a CFL number U dt / h = {:.3g} > 0.4 for the inlet speed: the front "
                      "needs substeps and the particles move far per step",
                      c.time.dt, cfl));
  }
  return w;
}

}  // namespace moldfill::io
