// The pivot order we give the direct solver for a Stokes system (geometric nested dissection of
// the regular grid with the saddle-point structure in mind) and the top-level split of that order
// that the two-subdomain solver uses (linalg::DirectSolver::set_domain_split).
#pragma once

#include <span>
#include <vector>

#include "mesh/Grid.h"
#include "stokes/RigidRings.h"

namespace moldfill::stokes {

/// Where the unknowns of a Stokes system are (see StokesSystem.h): u (2 per Q2 node), p (3 per
/// element), then μ and the particle rows.
struct DofLayout {
  const mesh::Grid* grid = nullptr;
  int n_total = 0;                     ///< all unknowns
  int mu_dof = -1;                     ///< the mean-pressure multiplier (−1: none)
  std::span<const int> point_dof;      ///< λ_k at point_dof[k], k a ring point (−1: inactive)
  std::span<const int> ring_dof;       ///< (U, V, ω) of ring i at ring_dof[i] (−1: prescribed)
  std::span<const int> point_element;  ///< element of point k (−1: inactive)
};

struct PivotOrder {
  std::vector<int> order;         ///< order[k]: the dof eliminated k-th (a permutation of all dofs)
  int n_first = 0, n_second = 0;  ///< sizes of the order's two top-level halves (0: a single element)
  /// Dofs of the halves that must join the interface of the two-subdomain solver.
  std::vector<int> interface_extras;
};

/// The order for the dofs; rr: the rings the layout's point and ring dofs belong to (may be null
/// when there are none).
PivotOrder nested_dissection(const DofLayout& dofs, const RigidRings* rr);

}  // namespace moldfill::stokes
