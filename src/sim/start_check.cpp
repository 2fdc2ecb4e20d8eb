#include "sim/start_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "concentration/concentration.h"
#include "particles/retraction.h"
#include "stokes/BoundaryConditions.h"
#include "stokes/RigidRings.h"

namespace moldfill::sim {

namespace {

/// A free particle left too few points by the rank rule.
struct Starved {
  int id = -1, kept = 0, n_points = 0;
  double radius = 0;
};

/// The rank rule at the first step on grid g: the rings of P (their collocation counts as the case
/// gives them on g), the walls wetted where the initial fill wets them (Simulation::update_wetting).
std::optional<Starved> starved_at_start(const Case& c, const mesh::Grid& g, const particles::ParticleSet& P) {
  std::vector<char> wetted;
  if (c.filling) {
    wetted.assign(g.n_q2_nodes(), 0);
    const auto nodal =
        concentration::nodal_mean_phi_q2(g, concentration::project_initial_fill(g, c.filling->fill_length()));
    for (int I = 0; I < g.n_q2_cols(); ++I) {
      if (g.q2_node_position(I, 0)[0] < c.filling->buffer_length - 1e-12 * c.length) continue;
      for (const int n : {g.q2_node(I, 0), g.q2_node(I, g.n_q2_rows() - 1)})
        if (nodal[n] >= 0.5) wetted[n] = 1;
    }
  }
  stokes::VelocityConstraints bc;
  try {
    bc = stokes::make_constraints(g, c.boundaries,
                                  c.filling ? c.filling->dry_walls : stokes::DryWalls::traction_free, wetted);
  } catch (const std::exception&) {
    return std::nullopt;  // boundaries that do not cover the sides (a case built in code): the solve says so
  }
  stokes::RigidRings rr;
  rr.rings.resize(P.size());
  for (int i = 0; i < P.size(); ++i) {
    auto& r = rr.rings[i];
    r.id = P.id[i];
    r.shape = P.shape(i);
    r.free = P.motion[i] == particles::Motion::free;
    r.first_point = static_cast<int>(rr.points.size());
    r.n_points = c.particles.collocation_points.value_or(
        particles::default_collocation_points(P.radius[i], g.hx(), g.hy_max()));
    const auto offsets = stokes::ring_offsets(
        g, r.shape, r.n_points,
        particles::collocation_alpha(c.particles.collocation_retraction, r.shape.radius, g.hx(), r.n_points),
        P.y[i]);
    r.inset = stokes::least_inset(r.shape, offsets);
    for (const auto& off : offsets) {
      stokes::RingPoint pt;
      pt.rx = off[0], pt.ry = off[1];
      pt.x = g.wrap_x(P.x[i] + off[0]), pt.y = P.y[i] + off[1];
      pt.particle = i;
      rr.points.push_back(pt);
    }
  }
  stokes::drop_redundant_points(g, bc, rr);
  for (const auto& r : rr.rings) {
    if (!r.free) continue;
    int kept = 0;
    for (int k = r.first_point; k < r.first_point + r.n_points; ++k) kept += rr.points[k].active;
    if (kept < 2) return Starved{r.id, kept, r.n_points, r.shape.radius};
  }
  return std::nullopt;
}

bool has_velocity_condition(const stokes::SideBc& side) {
  for (const auto& s : side.segments)
    if (s.type != stokes::BcType::traction_free) return true;
  return false;
}

}  // namespace

void check_particles_can_start(const Case& c, const mesh::Grid& grid, const particles::ParticleSet& P) {
  bool any_free = false;
  for (int i = 0; i < P.size(); ++i) any_free = any_free || P.motion[i] == particles::Motion::free;
  if (!any_free) return;
  const bool between_walls =
      has_velocity_condition(c.boundaries.bottom) && has_velocity_condition(c.boundaries.top);
  if (c.ny == 1 && between_walls)
    throw std::invalid_argument(
        "mesh: mesh.ny = 1 with free particles: every element touches both walls, and the rank rule of "
        "docs/method.md §2 leaves a particle too few collocation points (fewer than 2) to determine its "
        "motion; use mesh.ny >= 2");
  const auto starved = starved_at_start(c, grid, P);
  if (!starved) return;
  const double aspect = std::max(grid.hx() / grid.hy_min(), grid.hy_max() / grid.hx());  // the worst row
  const std::string remedy =
      aspect > 4 ? fmt::format("use elements closer to square (mesh.nx about {:g} for mesh.ny = {})",
                               std::ceil(c.length / c.height * c.ny), c.ny)
                 : std::string("use a finer mesh, fewer particles.collocation_points or larger particles");
  throw std::invalid_argument(fmt::format(
      "mesh: particle {} (radius {}) keeps only {} of its {} collocation points after the rank rule of "
      "docs/method.md §2 on this {} x {} mesh (elements {:g} x {}) at t = 0: at least 2 are needed to "
      "determine its motion; {}",
      starved->id, starved->radius, starved->kept, starved->n_points, c.nx, c.ny, grid.hx(),
      grid.graded() ? fmt::format("{:g} to {:g}", grid.hy_min(), grid.hy_max())
                    : fmt::format("{:g}", grid.hy_max()),
      remedy));
}

}  // namespace moldfill::sim
