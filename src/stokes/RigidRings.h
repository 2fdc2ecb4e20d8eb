// Rigid-ring particle constraints by point collocation (docs/method.md §1, §2), the rows that the particles
// add to the Stokes system:
//
//   momentum rows      + Σ_k λ_k · v(x_k)
//   constraint rows    u(x_k) − (U_i + ω_i k × (x_k − X_i)) = 0        (2 per point)
//   free particles     Σ_k λ_k = 0,   Σ_k (x_k − X_i) × λ_k = 0        (U_i, ω_i unknown)
//
// Sign of the reported load: with +Σ λ_k·v(x_k) on the left of the momentum equation, λ_k is the
// force the ring puts on the fluid with a minus sign, so the load of the fluid on the ring is
// F_i = +Σ_k λ_k and T_i = +Σ_k (x_k − X_i) × λ_k (a body towed at +U through fluid at rest has
// F_x < 0). It includes the body force on the fluid inside the ring; zero for free particles.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "mesh/Grid.h"
#include "particles/geometry.h"
#include "stokes/BoundaryConditions.h"
#include "stokes/Lubrication.h"

namespace moldfill::stokes {

struct RingPoint {
  double x = 0, y = 0;    // position in the domain (wrapped with periodic_x)
  double rx = 0, ry = 0;  // offset from the particle centre
  int particle = 0;
  bool active = true;  // false: outside the domain or dropped by the rank rule this step
};

struct Ring {
  int id = 0;               // for messages
  particles::Circle shape;  // the particle's shape; its points are the shape's boundary points
  double inset = 0;         // its points' least inset (α times the least of h_x and the rows' h_y)
  bool free = true;
  std::array<double, 3> velocity{0, 0, 0};  // (U, V, ω): given when prescribed, solved when free
  std::array<double, 3> load{0, 0, 0};      // (fx, fy, torque) from the multipliers
  std::array<double, 3> external{0, 0, 0};  // non-hydrodynamic force and torque (free rings)
  int first_point = 0, n_points = 0;
};

struct RigidRings {
  std::vector<Ring> rings;
  std::vector<RingPoint> points;
  int points_outside = 0;     // skipped: outside the domain
  int dropped_points = 0;     // dropped by the rank rule
  int windowed_clusters = 0;  // clusters the rank rule took by windows (drop_redundant_points)
  /// The lubricated gaps of this solve (Lubrication.h; empty unless particles.lubrication is on):
  /// their resistance enters the rings' rows, and the reported loads include it.
  std::vector<LubricationLink> lubrication;
  bool empty() const { return rings.empty(); }
};

/// Relative singular-value threshold of the per-element rank rule (see drop_redundant_points).
inline constexpr double rank_tolerance = 1e-2;
/// Smallest singular value (rows normalised) below which the cluster rule drops points.
inline constexpr double cluster_rank_tolerance = 1e-2;

/// The rank rule of docs/method.md §2. For each element, the constraint rows of its active points restricted
/// to the element's free velocity dofs (per component) must be independent: while the smallest
/// singular value of that small matrix is below rank_tolerance times the largest row norm, drop the
/// most crowded point — the one closest to a point of another ring (or to the wall for a ring's own
/// points) — and every point tied with it, so that mirror-image set-ups give mirror-image results.
/// Then the cluster rule: rings that share an element form a cluster, and the rows of its points
/// together with the P1 divergence rows of the elements they lie in, over the free velocity dofs
/// of those elements and each row normalised, must have a smallest singular value of at least
/// cluster_rank_tolerance; while not, drop the point(s) with the largest weight in the singular
/// vector. (Per-element independence is not enough: 32 points on a ring of radius h pass the
/// element test and leave the system singular; see docs/decisions.md.) A cluster of more than 2 000
/// such rows (≈ 60 rings of 16 points, dense suspensions) takes the rule by windows: its whole rows
/// are tested at once, and the points are chosen in windows of a few rings around each
/// near-dependence the test finds, until the whole passes (docs/decisions.md "The cluster rule by
/// windows").
/// Marks points outside the domain inactive (counted in points_outside).
void drop_redundant_points(const mesh::Grid& grid, const VelocityConstraints& bc, RigidRings& rr);

/// How many more points the cluster rule on whole clusters (never by windows) would drop from the
/// active points of rr, rr unchanged: 0 after drop_redundant_points when every cluster passes.
int cluster_rule_would_drop(const mesh::Grid& grid, const VelocityConstraints& bc, const RigidRings& rr);

/// The offsets from the centre (at height y_centre) of a ring's m collocation points
/// (particles.collocation_retraction, docs/method.md): point k at the angle 2πk/m, drawn in from the
/// circle by α h_x along x and by α h_y along y, h_y the height of the row the point's place on the
/// circle lies in (clamped to the domain). A ring in elements of aspect h_x / h_y acts as a disk
/// larger by about α h_x across the columns and α h_y across the rows; with one inset (α h_x) for
/// both, a free disk in shear on rows of h_y = 0.87 h_x turns with 1 + 2ω = 0.0136 instead of the
/// confinement's 0.0056 (docs/decisions.md "Ring radius").
std::vector<std::array<double, 2>> ring_offsets(const mesh::Grid& grid, const particles::Circle& shape, int m,
                                                double alpha, double y_centre);

/// The least inset of these offsets from the circle of radius R (the circle through the ring's
/// outermost points).
double least_inset(const particles::Circle& shape, std::span<const std::array<double, 2>> offsets);

/// How many of a ring's n_points collocation points (ring_offsets with this α) the cluster rule
/// keeps when the ring lies alone in the interior of this grid: the fewest over a 12 × 12 lattice
/// of centres in one element; -1 when such a ring does not fit in the grid. For the case warning on
/// too many points.
int points_kept_alone(const mesh::Grid& grid, const particles::Circle& shape, int n_points, double alpha = 0);

}  // namespace moldfill::stokes
