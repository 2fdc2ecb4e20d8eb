// Inertia-free generalized Newtonian flow on the regular grid, Q2 velocity / P1disc pressure:
//
//   find (u, p):  ∫ 2η* D(u):D(v) − ∫ p ∇·v = ∫ f·v      for all v
//                 −∫ q ∇·u                  = 0          for all q
//
// a symmetric indefinite saddle-point system, solved by a sparse direct factorization. Unknowns:
// [ u (2 per Q2 node) | p (3 per element) | μ (mean-pressure multiplier, only when the pressure is
// defined up to a constant) | extra rows (particle multipliers and velocities, see ExtraRows) ].
// Dirichlet dofs stay in the system with their coupling moved to the right-hand side, so the
// pattern (and the symbolic analysis) does not depend on which wall nodes are wetted.
//
// The pivot order for the direct solver: NestedDissection.h; the nonlinear loop: Picard.h; η* at
// the quadrature points: QuadratureViscosity.h.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <thread>
#include <vector>

#include "fe/Elements.h"
#include "linalg/DirectSolver.h"
#include "mesh/Grid.h"
#include "stokes/FlowProblem.h"
#include "stokes/NestedDissection.h"
#include "stokes/QuadratureViscosity.h"
#include "stokes/RigidRings.h"
#include "stokes/Solution.h"

namespace moldfill::stokes {

/// Time spent (seconds) and counters.
struct SolveTimes {
  double assembly = 0, analysis = 0, factorization = 0, solve = 0;
  double rank_rule = 0;  // drop_redundant_points (reported with the particles stage)
  int iterations = 0;
};

class StokesSystem {
 public:
  StokesSystem(const mesh::Grid& grid, linalg::Backend backend, int mumps_ordering = -1);

  const mesh::Grid& grid() const { return grid_; }
  int n_velocity_dofs() const { return 2 * grid_.n_q2_nodes(); }
  int n_pressure_dofs() const { return 3 * grid_.n_elements(); }

  /// Assemble with η* at every quadrature point (eta_q[n_quad·e + q]) and the problem's body
  /// force, velocity constraints and rigid rings (their active points); factorize and solve.
  /// Writes the free rings' velocities and every ring's load into *problem.rings. (The problem's
  /// fluid and φ are in eta_q already: quadrature_viscosity.)
  FlowSolution solve(std::span<const double> eta_q, const FlowProblem& problem);
  /// Only the assembly of solve(): the system (also assembled() until the next assembly).
  linalg::SystemView assemble(std::span<const double> eta_q, const FlowProblem& problem);

  /// With the factorization of the last solve() kept (same particles, same pattern): return
  /// M⁻¹(b − A x), M the last factorization, A and b the system with eta_q (not assembled: the
  /// fluid rows' residual from the stresses at the quadrature points).
  std::vector<double> frozen_correction(std::span<const double> eta_q, const FlowProblem& problem,
                                        std::span<const double> x);
  /// The whole solution vector of the last solve().
  const std::vector<double>& last_solution() const { return x_; }
  /// The system of the last solve as given to the direct solver, its right-hand side and our
  /// nested-dissection pivot order for it (for bench/: the system dumped for other solvers).
  linalg::SystemView assembled() const { return {&A_, n_total_, xi_, xj_, xv_}; }
  const std::vector<double>& assembled_rhs() const { return rhs_; }
  std::vector<int> pivot_order(const RigidRings* rr) const { return nested_dissection(layout(), rr).order; }
  /// Velocity and pressure of a solution vector x; the rings' velocities and loads into *rings.
  FlowSolution extract(std::span<const double> x, RigidRings* rings) const;

  const linalg::DirectSolver& solver() const { return *solver_; }
  /// Time spent in assembly, analysis, factorization and solves since the last reset_times().
  const SolveTimes& times() const { return times_; }
  void reset_times() { times_ = {}; }
  /// Forget the symbolic analysis (and any other state reused across solves).
  void reset_reuse() { analysed_.valid = false; }
  /// false: the plain pipeline, a symbolic analysis at every solve (solver.reuse: none).
  void set_reuse(bool reuse) { reuse_ = reuse; }

 private:
  bool prepare(std::span<const double> eta_q, const FlowProblem& problem);
  DofLayout layout() const;
  void build_pattern(bool with_nullspace);
  void assemble_fluid(std::span<const double> eta_q, const BodyForce& f, const VelocityConstraints& bc);
  void assemble_rings(const VelocityConstraints& bc, const RigidRings& rr);
  void add_body_force(int e, const BodyForce& f, std::span<double> v) const;
  void fluid_residual(std::span<const double> eta_q, const BodyForce& f, const VelocityConstraints& bc,
                      std::span<const double> x, std::span<double> r) const;
  /// fn(e) for every element. Two threads when we may use two cores (the solver's worker waits
  /// meanwhile): the element columns left of the middle one and right of it share no node, so no
  /// entry of A or b; the middle column (and, periodic, the last, which shares nodes with the
  /// first) follows alone. Measured on bench-450-carreau: bench/README.md lever (j).
  template <class Fn>
  void for_each_element(Fn&& fn) const {
    const int nx = grid_.nx(), ny = grid_.ny();
    auto columns = [&](int i0, int i1) {
      for (int j = 0; j < ny; ++j)
        for (int i = i0; i < i1; ++i) fn(grid_.element(i, j));
    };
    if (linalg::thread_count() >= 2 && nx >= 8) {
      const int mid = nx / 2, last = grid_.periodic_x() ? nx - 1 : nx;
      std::thread left([&] { columns(0, mid); });
      columns(mid + 1, last);
      left.join();
      columns(mid, mid + 1);
      if (last < nx) columns(last, nx);
    } else {
      columns(0, nx);
    }
  }

  const mesh::Grid& grid_;
  linalg::Backend backend_;
  std::unique_ptr<linalg::DirectSolver> solver_;
  linalg::SymmetricMatrix A_;
  std::vector<double> rhs_;
  bool reuse_ = true;
  SolveTimes times_;
  std::vector<double> x_;
  bool pattern_nullspace_ = false, pattern_built_ = false, analysed_with_rings_ = false;
  // The last symbolic analysis: valid (of the current fluid pattern), and with particles the
  // pattern of their rows and our pivot order then (a solve with the same ones reuses it).
  struct Analysed {
    bool valid = false;
    int n_total = 0;
    std::vector<int> xi, xj;
    PivotOrder order;
  } analysed_;
  // Particle rows of this step: extra entries and their dofs (after the fluid and μ).
  std::vector<int> xi_, xj_;
  std::vector<double> xv_;
  std::vector<int> point_dof_, ring_dof_;  // λ_k at point_dof_[k] (−1 inactive), (U,V,ω) at ring_dof_[i]
  std::vector<int> point_element_;         // element of point k (−1 inactive)
  int mumps_ordering_ = -1;
  int n_total_ = 0;
  int n_dofs_ = 0, mu_dof_ = -1;
  // Per element: position in A_.values() of local pair (l1, l2), 21 × 21, or -1 (lower triangle).
  std::vector<int> elem_pos_;
  std::vector<int> mu_pos_;  // position of (p_e0, μ) per element
  int mu_diag_pos_ = -1;
  // Reference data per quadrature point q: Q2 values; per row kind (Grid::row_kind: one on uniform
  // rows, one per graded row) the physical gradients, the Jacobian and the divergence block.
  fe::QuadratureRule quad_;
  std::array<std::array<double, 9>, n_quad> N_;
  struct RowKernel {
    std::array<std::array<double, 9>, n_quad> Nx, Ny;
    // Divergence block B[k][l] = −∫ ψ_k ∂_c φ_a (l = 2a + c), identical on every element of the row.
    std::array<std::array<double, 18>, 3> B{};
    double detJ = 0, area = 0;
  };
  std::vector<RowKernel> rows_;
  const RowKernel& row_kernel(int e) const { return rows_[grid_.row_kind(grid_.element_j(e))]; }
};

}  // namespace moldfill::stokes
