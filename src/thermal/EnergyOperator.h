// Diffusion of θ by the symmetric interior penalty method (SIPG) in the Q1disc space of φ
// (docs/method.md §7), with the capacity c* in the mass matrix:
//
//   find θ:  ∫ c* w θ / Δt + (1/Pe) a(θ, w) = ∫ c* w θ* / Δt + (1/Pe) g(w) + ∫ w s   for all w ∈ Q1disc,
//
//   a(θ, w) = Σ_K ∫_K k* ∇θ·∇w − Σ_e ∫_e ({k*∂nθ}[w] + {k*∂nw}[θ] − σ_e [θ][w])        (interior edges)
//           + Σ_D ∫_e (−k* ∂nθ w − k* ∂nw θ + σ_e θ w) + Σ_R ∫_e Bi θ w                (Dirichlet, Robin)
//   g(w)    = Σ_D ∫_e (−k* ∂nw θ_D + σ_e θ_D w)
//
// [v] = v_m − v_p, {q} = (q_m + q_p)/2 across an edge with normal n from m to p (outward on the
// boundary); σ_e = 10 max k* / h_n (h_n the elements' size across the edge, the smaller of the two).
// Natural edges (insulated walls, outlets) add nothing: no diffusive flux. With w = 1 every interior
// term cancels, so ∫ c* (θ − θ*) = Δt (boundary heat inflow + ∫ s) exactly (boundary_inflow()).
// Quadrature: 3 × 3 Gauss per element and 3 Gauss points per edge (c*, k* are asked at those points:
// they jump inside elements at the front and at the disks). Steady problems: Δt = ∞.
#pragma once

#include <Eigen/Sparse>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "mesh/Grid.h"
#include "thermal/Materials.h"

namespace moldfill::thermal {

/// The diffusive condition at a boundary point: none (no diffusive flux), θ = value, or
/// −k* ∂θ/∂n = value θ (Robin, value = Bi).
struct WallPoint {
  enum Kind : char { natural, dirichlet, robin } kind = natural;
  double value = 0;
};
/// The condition at the point s of a side (x on bottom/top, y on left/right); left/right are never
/// asked with periodic_x.
using WallCondition = std::function<WallPoint(mesh::Side side, double s)>;

class EnergyOperator {
 public:
  static constexpr double penalty = 10;
  explicit EnergyOperator(const mesh::Grid& grid);
  ~EnergyOperator();
  EnergyOperator(const EnergyOperator&) = delete;
  EnergyOperator& operator=(const EnergyOperator&) = delete;

  /// Assembles M_c/Δt + a/Pe (dt = ∞: a/Pe alone) and the Dirichlet data g/Pe, and keeps what
  /// boundary_inflow() needs. The factorization is made when a solve needs it.
  void assemble(const Materials& mat, const WallCondition& wall, double peclet, double dt);
  /// Factorizes the assembled matrix (solve(b) does when the last assemble has not been). The
  /// pattern is the grid's (element blocks and face neighbours), fixed at construction: CHOLMOD's
  /// symbolic analysis (METIS ordering, supernodes) is done at the first call only, later calls
  /// refactorize the values.
  void factorize();
  /// The symbolic analysis (once; factorize() does it too).
  void analyze();
  /// How many symbolic analyses and numeric factorizations this operator has done (1 and the number of
  /// factorize() calls, by the above).
  int analyses() const;
  int factorizations() const;
  /// The system's matrix (after assemble).
  const Eigen::SparseMatrix<double>& matrix() const { return A_; }
  /// g/Pe of the last assemble.
  const std::vector<double>& dirichlet_rhs() const { return g_; }
  /// Solves the assembled system by the factorization (made here if assemble did not): b (the
  /// right-hand side) is overwritten by θ.
  void solve(std::span<double> b);
  /// The same by conjugate gradients preconditioned by the inverses of the element blocks (block
  /// Jacobi), started from guess, to ‖b − Aθ‖ ≤ cg_tolerance ‖b‖; then θ += c, the constant c that
  /// makes the residual sum to zero, so that the heat balance (the w = 1 row, boundary_inflow())
  /// holds to round-off as with the factorization. When CG has not converged in cg_budget()
  /// iterations (diffusion-dominated systems: large k*Δt/(c* Pe h²)), the factorization solves this
  /// system and the next direct_after_failure ones. Deterministic: the same choices on a rerun or a
  /// restart. Measured on bench-450's system (docs/decisions.md "Heat"): 63 iterations, 0.058 s
  /// against 0.18 s for the numeric factorization; θ within 1.5e-11 of it.
  void solve(std::span<double> b, std::span<const double> guess);
  /// The block-Jacobi conjugate gradients of solve(b, guess) alone: x (the start on entry) until
  /// ‖b − Ax‖ ≤ tol ‖b‖ or max_iterations; returns the iterations, negative when not converged.
  int conjugate_gradients(std::span<double> x, std::span<const double> b, double tol,
                          int max_iterations) const;
  /// With false (solver.energy: direct), solve(b, guess) is solve(b).
  void set_iterative(bool on) { iterative_ = on; }
  static constexpr double cg_tolerance = 1e-14;
  static constexpr int direct_after_failure = 20;
  /// The most CG iterations a solve may take: as many as cost the factorization's flops and one
  /// triangular solve (from the symbolic analysis, which solve(b, guess) does once), in [10, 2000].
  int cg_budget() const;
  /// Solves done by CG (solve with a guess) and CG iterations over them, and solves by the factorization.
  int cg_solves() const;
  long cg_iterations() const;
  int direct_solves() const;
  /// out = M_c θ with the materials of the last assemble.
  void mass_times(std::span<const double> theta, std::span<double> out) const;
  /// ∫ c* θ with the materials of the last assemble.
  double capacity_integral(std::span<const double> theta) const;
  /// The diffusive heat flowing in through each side (indexed by mesh::Side) at the rate
  /// −(1/Pe) [Σ_D ∫ (−k* ∂nθ + σ (θ − θ_D)) + Σ_R ∫ Bi θ]: what the w = 1 row of the scheme says.
  std::array<double, 4> boundary_inflow(std::span<const double> theta) const;
  /// out[4e + k] += coef ∫_K N_k s, s given at the 3 × 3 Gauss points (fe::gauss_square(3) order,
  /// s_q[9e + q]).
  void add_source(std::span<const double> s_q, double coef, std::span<double> out) const;
  /// The element mass matrices with c* (4 × 4 per element, row-major), of the last assemble.
  const std::vector<std::array<double, 16>>& capacity_mass() const { return Mc_; }
  const mesh::Grid& grid() const { return grid_; }
  int n_dofs() const { return 4 * grid_.n_elements(); }

 private:
  struct Edge {
    int m = -1, p = -1;  // −1: outside (boundary edge)
    bool vertical = true;
    std::array<int, 32> offset{};  // value positions of the (m,p) and (p,m) blocks in A_
  };
  // a boundary edge's Dirichlet/Robin terms, kept for boundary_inflow()
  struct BoundaryTerm {
    int e = 0, side = 0;
    double w[3] = {}, k[3] = {}, sigma[3] = {}, value[3] = {};
    char kind[3] = {};
    std::array<std::array<double, 4>, 3> N{}, dn{};  // traces and outward normal derivatives
  };
  mesh::Grid grid_;
  std::vector<Edge> edges_;
  std::vector<std::array<int, 16>> diag_offset_;  // per element block
  std::vector<std::array<double, 16>> Mc_;
  std::vector<BoundaryTerm> boundary_;
  std::vector<double> g_;
  double peclet_ = 1;
  bool iterative_ = true;
  Eigen::SparseMatrix<double> A_;
  // the melt's blocks per row (c* = k* = 1 at every point; see assemble), for 1/Pe = cache_ip_:
  // element [M, K] per row j, interior edges' [mm, mp, pm, pp] per row j of p
  double cache_ip_ = 0;
  std::vector<std::optional<std::array<std::array<double, 16>, 2>>> melt_element_;
  std::vector<std::optional<std::array<std::array<double, 16>, 4>>> melt_vertical_, melt_horizontal_;
  struct Factor;  // the sparse Cholesky factorization (EnergyOperator.cpp)
  std::unique_ptr<Factor> factor_;
};

}  // namespace moldfill::thermal
