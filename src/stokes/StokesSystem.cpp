#include "stokes/StokesSystem.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace moldfill::stokes {

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
constexpr int n_local = 21;  // 18 velocity (2a + c) + 3 pressure (18 + k)
}  // namespace

StokesSystem::StokesSystem(const mesh::Grid& grid, linalg::Backend backend, int mumps_ordering)
    : grid_(grid),
      backend_(backend),
      solver_(linalg::make_solver(backend, mumps_ordering)),
      quad_(fe::gauss_square(n_quad_1d)) {
  const double jx = 2 / grid.hx(), jy = 2 / grid.hy();
  const double detJ = 0.25 * grid.hx() * grid.hy();
  for (int q = 0; q < n_quad; ++q) {
    std::array<double, 9> gx{}, gy{};
    N_[q] = fe::Q2::values(quad_.xi[q], quad_.eta[q]);
    fe::Q2::gradients(quad_.xi[q], quad_.eta[q], gx, gy);
    for (int a = 0; a < 9; ++a) {
      Nx_[q][a] = jx * gx[a];
      Ny_[q][a] = jy * gy[a];
    }
    const auto psi = fe::P1disc::values(0.5 * quad_.xi[q] * grid.hx(), 0.5 * quad_.eta[q] * grid.hy());
    const double w = quad_.w[q] * detJ;
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 9; ++a) {
        B_[k][2 * a] -= w * psi[k] * Nx_[q][a];
        B_[k][2 * a + 1] -= w * psi[k] * Ny_[q][a];
      }
  }
}

void StokesSystem::build_pattern(bool with_nullspace) {
  const int n_u = n_velocity_dofs(), n_p = n_pressure_dofs();
  n_dofs_ = n_u + n_p + (with_nullspace ? 1 : 0);
  mu_dof_ = with_nullspace ? n_u + n_p : -1;
  const int n_el = grid_.n_elements();
  std::vector<std::pair<int, int>> entries;
  entries.reserve(static_cast<std::size_t>(n_el) * n_local * n_local / 2 + 2 * n_el);
  std::vector<int> g(n_local);
  auto local_dofs = [&](int e) {
    const auto nodes = grid_.element_q2_nodes(e);
    for (int a = 0; a < 9; ++a) g[2 * a] = 2 * nodes[a], g[2 * a + 1] = 2 * nodes[a] + 1;
    for (int k = 0; k < 3; ++k) g[18 + k] = n_u + 3 * e + k;
  };
  for (int e = 0; e < n_el; ++e) {
    local_dofs(e);
    for (int l1 = 0; l1 < n_local; ++l1)
      for (int l2 = 0; l2 < n_local; ++l2)
        if (g[l1] <= g[l2] && !(l1 >= 18 && l2 >= 18 && l1 != l2)) entries.emplace_back(g[l1], g[l2]);
    if (with_nullspace) entries.emplace_back(n_u + 3 * e, mu_dof_);
  }
  if (with_nullspace) entries.emplace_back(mu_dof_, mu_dof_);
  A_ = linalg::SymmetricMatrix(n_dofs_, std::move(entries));
  elem_pos_.assign(static_cast<std::size_t>(n_el) * n_local * n_local, -1);
  mu_pos_.assign(with_nullspace ? n_el : 0, -1);
  for (int e = 0; e < n_el; ++e) {
    local_dofs(e);
    int* pos = &elem_pos_[static_cast<std::size_t>(e) * n_local * n_local];
    for (int l1 = 0; l1 < n_local; ++l1)
      for (int l2 = 0; l2 < n_local; ++l2)
        if (g[l1] <= g[l2]) pos[l1 * n_local + l2] = static_cast<int>(A_.find(g[l1], g[l2]));
    if (with_nullspace) mu_pos_[e] = static_cast<int>(A_.find(n_u + 3 * e, mu_dof_));
  }
  if (with_nullspace) mu_diag_pos_ = static_cast<int>(A_.find(mu_dof_, mu_dof_));
  rhs_.assign(n_dofs_, 0.0);
  pattern_nullspace_ = with_nullspace;
  pattern_built_ = true;
  analysed_ = false;
}

void StokesSystem::assemble(std::span<const double> eta_q, const BodyForce& f,
                            const VelocityConstraints& bc) {
  const int n_el = grid_.n_elements();
  if (static_cast<int>(eta_q.size()) != n_quad * n_el)
    throw std::invalid_argument("assemble: eta_q must hold 9 values per element");
  A_.set_zero();
  std::fill(rhs_.begin(), rhs_.end(), 0.0);
  auto vals = A_.values();
  const double detJ = 0.25 * grid_.hx() * grid_.hy();
  const double area = grid_.hx() * grid_.hy();
  std::array<double, n_local * n_local> K{};
  for (int e = 0; e < n_el; ++e) {
    K.fill(0.0);
    // 2η D(φ_a e_c) : D(φ_b e_d) summed over quadrature points
    for (int q = 0; q < n_quad; ++q) {
      const double we = quad_.w[q] * detJ * eta_q[n_quad * e + q];
      const auto &X = Nx_[q], &Y = Ny_[q];
      for (int a = 0; a < 9; ++a) {
        const double xa = we * X[a], ya = we * Y[a];
        double* Kux = &K[(2 * a) * n_local];
        double* Kvy = &K[(2 * a + 1) * n_local];
        for (int b = 0; b < 9; ++b) {
          Kux[2 * b] += 2 * xa * X[b] + ya * Y[b];
          Kux[2 * b + 1] += ya * X[b];
          Kvy[2 * b] += xa * Y[b];
          Kvy[2 * b + 1] += 2 * ya * Y[b] + xa * X[b];
        }
      }
    }
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 18; ++l) {
        K[l * n_local + 18 + k] = B_[k][l];
        K[(18 + k) * n_local + l] = B_[k][l];
      }
    const int* pos = &elem_pos_[static_cast<std::size_t>(e) * n_local * n_local];
    for (int l = 0; l < n_local * n_local; ++l)
      if (pos[l] >= 0) vals[pos[l]] += K[l];
    if (!f.empty()) {
      const auto nodes = grid_.element_q2_nodes(e);
      for (int q = 0; q < n_quad; ++q) {
        const double w = quad_.w[q] * detJ;
        auto fq = f.uniform;
        if (f.field) {
          const auto xy =
              grid_.to_physical(grid_.element_i(e), grid_.element_j(e), quad_.xi[q], quad_.eta[q]);
          const auto g = f.field(xy[0], xy[1]);
          fq[0] += g[0], fq[1] += g[1];
        }
        for (int a = 0; a < 9; ++a) {
          rhs_[2 * nodes[a]] += w * fq[0] * N_[q][a];
          rhs_[2 * nodes[a] + 1] += w * fq[1] * N_[q][a];
        }
      }
    }
    if (pattern_nullspace_) vals[mu_pos_[e]] = area;  // Σ_e |K| p_e0 = 0: mean-zero pressure
  }
  // Dirichlet dofs: move their columns to the rhs, keep the assembled diagonal (its scale).
  const auto rp = A_.row_ptr();
  const auto cols = A_.cols();
  const int n_u = n_velocity_dofs();
  for (int r = 0; r < n_dofs_; ++r) {
    const bool fr = r < n_u && bc.fixed[r];
    for (int k = rp[r]; k < rp[r + 1]; ++k) {
      const int c = cols[k];
      if (c == r) continue;
      const bool fc = c < n_u && bc.fixed[c];
      if (!fr && !fc) continue;
      if (fc && !fr) rhs_[r] -= vals[k] * bc.value[c];
      if (fr && !fc) rhs_[c] -= vals[k] * bc.value[r];
      vals[k] = 0;
    }
  }
  for (int r = 0; r < n_u; ++r)
    if (bc.fixed[r]) rhs_[r] = vals[rp[r]] * bc.value[r];  // the diagonal is first in its row
}

void StokesSystem::assemble_rings(const VelocityConstraints& bc, const RigidRings& rr) {
  xi_.clear(), xj_.clear(), xv_.clear();
  point_dof_.assign(rr.points.size(), -1);
  ring_dof_.assign(rr.rings.size(), -1);
  int next = n_dofs_;
  for (std::size_t k = 0; k < rr.points.size(); ++k)
    if (rr.points[k].active) point_dof_[k] = next, next += 2;
  for (std::size_t i = 0; i < rr.rings.size(); ++i)
    if (rr.rings[i].free) ring_dof_[i] = next, next += 3;
  n_total_ = next;
  rhs_.resize(n_total_);
  std::fill(rhs_.begin() + n_dofs_, rhs_.end(), 0.0);
  auto add = [&](int i, int j, double v) { xi_.push_back(i), xj_.push_back(j), xv_.push_back(v); };
  for (std::size_t k = 0; k < rr.points.size(); ++k) {
    const int l = point_dof_[k];
    if (l < 0) continue;
    const auto& pt = rr.points[k];
    const auto loc = grid_.locate(pt.x, pt.y);
    const auto nodes = grid_.element_q2_nodes(grid_.element(loc.i, loc.j));
    const auto N = fe::Q2::values(loc.xi, loc.eta);
    for (int a = 0; a < 9; ++a)
      for (int c = 0; c < 2; ++c) {
        const int dof = 2 * nodes[a] + c;
        if (bc.fixed[dof]) {
          rhs_[l + c] -= N[a] * bc.value[dof];  // known wall velocity moves to the rhs
        } else {
          add(dof, l + c, N[a]);
        }
      }
    add(l, l, 0.0), add(l + 1, l + 1, 0.0);
    const Ring& ring = rr.rings[pt.particle];
    const int r = ring_dof_[pt.particle];
    if (r >= 0) {  // − (U + ω k × r):  k × r = (−r_y, r_x)
      add(l, r, -1.0);
      add(l + 1, r + 1, -1.0);
      add(l, r + 2, pt.ry);
      add(l + 1, r + 2, -pt.rx);
    } else {
      rhs_[l] += ring.velocity[0] - ring.velocity[2] * pt.ry;
      rhs_[l + 1] += ring.velocity[1] + ring.velocity[2] * pt.rx;
    }
  }
  // free rows: −Σλ = F_ext, −Σ r×λ = T_ext (load + external = 0)
  for (std::size_t i = 0; i < rr.rings.size(); ++i)
    if (ring_dof_[i] >= 0)
      for (int c = 0; c < 3; ++c) {
        add(ring_dof_[i] + c, ring_dof_[i] + c, 0.0);
        rhs_[ring_dof_[i] + c] = rr.rings[i].external[c];
      }
}

FlowSolution StokesSystem::solve(std::span<const double> eta_q, const BodyForce& f,
                                 const VelocityConstraints& bc, SolveTimes& times, RigidRings* rings) {
  const double t0 = now();
  if (!pattern_built_ || pattern_nullspace_ != bc.pressure_nullspace) build_pattern(bc.pressure_nullspace);
  assemble(eta_q, f, bc);
  const bool with_rings = rings && !rings->empty();
  if (with_rings) {
    assemble_rings(bc, *rings);
    for (std::size_t i = 0; i < rings->rings.size(); ++i) {
      int n_active = 0;
      const Ring& r = rings->rings[i];
      for (int k = r.first_point; k < r.first_point + r.n_points; ++k) n_active += rings->points[k].active;
      if (r.free && n_active < 2)
        throw std::runtime_error(
            "particle " + std::to_string(r.id) + ": only " + std::to_string(n_active) +
            " collocation point(s) left after the rank rule: its motion is undetermined");
    }
  } else {
    xi_.clear(), xj_.clear(), xv_.clear();
    n_total_ = n_dofs_;
    rhs_.resize(n_dofs_);
  }
  const linalg::SystemView sys{&A_, n_total_, xi_, xj_, xv_};
  const double t1 = now();
  times.assembly += t1 - t0;
  const auto& st = solver_->stats();
  const double ta = st.t_analysis, tf = st.t_factorization, ts = st.t_solve;
  // The fluid-only pattern is analysed once; particle rows change the pattern every step.
  if (!analysed_ || with_rings || analysed_with_rings_) {
    solver_->analyze(sys);
    analysed_ = true;
    analysed_with_rings_ = with_rings;
  }
  try {
    solver_->factorize(sys);
  } catch (const std::runtime_error& e) {
    std::string msg = e.what();
    if (with_rings) msg += " (with " + std::to_string(rings->rings.size()) + " particles: a near contact?)";
    throw std::runtime_error(msg);
  }
  std::vector<double> x = rhs_;
  solver_->solve(x);
  times.analysis += st.t_analysis - ta;
  times.factorization += st.t_factorization - tf;
  times.solve += st.t_solve - ts;
  for (double v : x)
    if (!std::isfinite(v)) throw std::runtime_error("Stokes solve produced a NaN or Inf");
  FlowSolution s;
  const int n_u = n_velocity_dofs(), n_p = n_pressure_dofs();
  s.velocity.assign(x.begin(), x.begin() + n_u);
  s.pressure.assign(x.begin() + n_u, x.begin() + n_u + n_p);
  if (with_rings) {
    for (auto& r : rings->rings) r.load = {0, 0, 0};
    for (std::size_t k = 0; k < rings->points.size(); ++k) {
      if (point_dof_[k] < 0) continue;
      const auto& pt = rings->points[k];
      const double lx = x[point_dof_[k]], ly = x[point_dof_[k] + 1];
      auto& load = rings->rings[pt.particle].load;
      load[0] += lx;
      load[1] += ly;
      load[2] += pt.rx * ly - pt.ry * lx;
    }
    for (std::size_t i = 0; i < rings->rings.size(); ++i)
      if (ring_dof_[i] >= 0)
        for (int c = 0; c < 3; ++c) rings->rings[i].velocity[c] = x[ring_dof_[i] + c];
  }
  return s;
}

std::vector<double> quadrature_viscosity(const mesh::Grid& grid, const rheology::FluidModel& fluid,
                                         double eta_air, std::span<const double> phi,
                                         const FlowSolution& flow) {
  const auto quad = fe::gauss_square(n_quad_1d);
  const int n_el = grid.n_elements();
  std::vector<double> eta(static_cast<std::size_t>(n_quad) * n_el);
  const bool newtonian = rheology::is_newtonian(fluid);
  const bool have_u = !flow.velocity.empty();
  std::array<std::array<double, 4>, n_quad> Q1v{};
  for (int q = 0; q < n_quad; ++q) Q1v[q] = fe::Q1::values(quad.xi[q], quad.eta[q]);
  const double eta_const = newtonian ? rheology::fluid_viscosity(fluid, 0.0) : 0.0;
  for (int e = 0; e < n_el; ++e) {
    const int i = grid.element_i(e), j = grid.element_j(e);
    for (int q = 0; q < n_quad; ++q) {
      double ef = eta_const;
      if (!newtonian) {
        const double g = have_u ? evaluate(grid, flow, i, j, quad.xi[q], quad.eta[q]).shear_rate() : 0.0;
        ef = rheology::fluid_viscosity(fluid, g);
      }
      double ph = 1;
      if (!phi.empty()) {
        ph = 0;
        for (int k = 0; k < 4; ++k) ph += Q1v[q][k] * phi[4 * e + k];
      }
      eta[n_quad * e + q] = rheology::mixture_viscosity(ef, eta_air, ph);
    }
  }
  return eta;
}

FlowSolution solve_flow(StokesSystem& system, const rheology::FluidModel& fluid, double eta_air,
                        std::span<const double> phi, const BodyForce& f, const VelocityConstraints& bc,
                        const FlowSolution& initial, const PicardOptions& options, SolveTimes& times,
                        RigidRings* rings) {
  if (rings) drop_redundant_points(system.grid(), bc, *rings);
  const bool newtonian = rheology::is_newtonian(fluid);
  FlowSolution u = initial;
  for (int it = 1; it <= options.max_iter; ++it) {
    const auto eta = quadrature_viscosity(system.grid(), fluid, eta_air, phi, u);
    FlowSolution next = system.solve(eta, f, bc, times, rings);
    times.iterations = it;
    if (newtonian) return next;
    double d2 = 0, n2 = 0;
    for (std::size_t k = 0; k < next.velocity.size(); ++k) {
      const double prev = u.velocity.empty() ? 0.0 : u.velocity[k];
      d2 += (next.velocity[k] - prev) * (next.velocity[k] - prev);
      n2 += next.velocity[k] * next.velocity[k];
    }
    u = std::move(next);
    if (d2 <= options.tol * options.tol * n2) return u;
  }
  throw std::runtime_error(
      "Picard iteration did not converge in " + std::to_string(options.max_iter) +
      " iterations (solver.picard_max_iter) to solver.picard_tol = " + std::to_string(options.tol));
}

}  // namespace moldfill::stokes
