#include "stokes/StokesSystem.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stokes/NestedDissection.h"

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
      mumps_ordering_(mumps_ordering),
      quad_(fe::gauss_square(n_quad_1d)) {
  for (int q = 0; q < n_quad; ++q) N_[q] = fe::Q2::values(quad_.xi[q], quad_.eta[q]);
  rows_.resize(grid.n_row_kinds());
  for (int j = 0; j < grid.ny(); ++j) {
    RowKernel& R = rows_[grid.row_kind(j)];
    if (R.detJ > 0) continue;
    const double hy = grid.hy(j);
    const double jx = 2 / grid.hx(), jy = 2 / hy;
    R.detJ = 0.25 * grid.hx() * hy;
    R.area = grid.hx() * hy;
    for (int q = 0; q < n_quad; ++q) {
      std::array<double, 9> gx{}, gy{};
      fe::Q2::gradients(quad_.xi[q], quad_.eta[q], gx, gy);
      for (int a = 0; a < 9; ++a) {
        R.Nx[q][a] = jx * gx[a];
        R.Ny[q][a] = jy * gy[a];
      }
      const auto psi = fe::P1disc::values(0.5 * quad_.xi[q] * grid.hx(), 0.5 * quad_.eta[q] * hy);
      const double w = quad_.w[q] * R.detJ;
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 9; ++a) {
          R.B[k][2 * a] -= w * psi[k] * R.Nx[q][a];
          R.B[k][2 * a + 1] -= w * psi[k] * R.Ny[q][a];
        }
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
  analysed_.valid = false;
}

void StokesSystem::assemble_fluid(std::span<const double> eta_q, const BodyForce& f,
                                  const VelocityConstraints& bc) {
  const int n_el = grid_.n_elements();
  if (static_cast<int>(eta_q.size()) != n_quad * n_el)
    throw std::invalid_argument(
        fmt::format("assemble: eta_q holds {} values, {} expected (9 per element, {} elements)", eta_q.size(),
                    n_quad * n_el, n_el));
  A_.set_zero();
  std::fill(rhs_.begin(), rhs_.end(), 0.0);

  auto vals = A_.values();
  auto element = [&](int e) {
    const RowKernel& R = row_kernel(e);
    std::array<double, n_local * n_local> K{};
    // 2η D(φ_a e_c) : D(φ_b e_d) summed over quadrature points
    for (int q = 0; q < n_quad; ++q) {
      const double we = quad_.w[q] * R.detJ * eta_q[n_quad * e + q];
      const auto &X = R.Nx[q], &Y = R.Ny[q];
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
        K[l * n_local + 18 + k] = R.B[k][l];
        K[(18 + k) * n_local + l] = R.B[k][l];
      }
    const int* pos = &elem_pos_[static_cast<std::size_t>(e) * n_local * n_local];
    for (int l = 0; l < n_local * n_local; ++l)
      if (pos[l] >= 0) vals[pos[l]] += K[l];
    if (!f.empty()) add_body_force(e, f, rhs_);
    if (pattern_nullspace_) vals[mu_pos_[e]] = R.area;  // Σ_e |K| p_e0 = 0: mean-zero pressure
  };
  for_each_element(element);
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
  point_element_.assign(rr.points.size(), -1);
  for (std::size_t k = 0; k < rr.points.size(); ++k) {
    const int l = point_dof_[k];
    if (l < 0) continue;
    const auto& pt = rr.points[k];
    const auto loc = grid_.locate(pt.x, pt.y);
    point_element_[k] = grid_.element(loc.i, loc.j);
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
  // lubrication (Lubrication.h): its load −K v joins the free rows' balance, −Σλ + K v = F_ext; the
  // velocities of prescribed rings and walls go to the right-hand side. One entry per coupling
  // (upper triangle in the global numbering; duplicates sum).
  for (const LubricationLink& link : rr.lubrication) {
    const auto K = link.matrix();
    const int body[2] = {link.a, link.b};
    auto dof = [&](int s) { return body[s] >= 0 ? ring_dof_[body[s]] : -1; };
    auto known = [&](int s, int d) {
      return body[s] >= 0 ? rr.rings[body[s]].velocity[d] : link.wall_velocity[d];
    };
    for (int s = 0; s < 2; ++s) {
      const int ds = dof(s);
      if (ds < 0) continue;
      for (int t = 0; t < 2; ++t) {
        const int dt = dof(t);
        for (int c = 0; c < 3; ++c)
          for (int d = 0; d < 3; ++d) {
            const double k = K[6 * (3 * s + c) + 3 * t + d];
            if (dt < 0)
              rhs_[ds + c] -= k * known(t, d);
            else if (ds + c <= dt + d && k != 0)
              add(ds + c, dt + d, k);
          }
      }
    }
  }
}

bool StokesSystem::prepare(std::span<const double> eta_q, const FlowProblem& problem) {
  const double t0 = now();
  const VelocityConstraints& bc = problem.bc;
  RigidRings* rings = problem.rings;
  if (!pattern_built_ || pattern_nullspace_ != bc.pressure_nullspace) build_pattern(bc.pressure_nullspace);
  assemble_fluid(eta_q, problem.body_force, bc);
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
  times_.assembly += now() - t0;
  return with_rings;
}

linalg::SystemView StokesSystem::assemble(std::span<const double> eta_q, const FlowProblem& problem) {
  prepare(eta_q, problem);
  return assembled();
}

DofLayout StokesSystem::layout() const {
  return {&grid_, n_total_, mu_dof_, point_dof_, ring_dof_, point_element_};
}

FlowSolution StokesSystem::solve(std::span<const double> eta_q, const FlowProblem& problem) {
  RigidRings* rings = problem.rings;
  const bool with_rings = prepare(eta_q, problem);
  const linalg::SystemView sys = assembled();
  const auto& st = solver_->stats();
  const double ta = st.t_analysis, tf = st.t_factorization, ts = st.t_solve;
  // The symbolic analysis depends only on the pattern and the pivot order: with reuse it is redone
  // only when one of them changed since the last analysis. Without particles that is once per run;
  // with particles whenever a collocation point entered another element, the rank rule dropped or
  // restored a point, or a lubrication pair came or went (on the benchmarks: every step,
  // bench/README.md "The symbolic analysis on the new mesh").
  const bool our_order = backend_ == linalg::Backend::mumps && mumps_ordering_ < 0;
  PivotOrder p;
  if (our_order && (!reuse_ || !analysed_.valid || with_rings || analysed_with_rings_))
    p = nested_dissection(layout(), with_rings ? rings : nullptr);
  bool analyse = !reuse_ || !analysed_.valid || with_rings != analysed_with_rings_;
  if (!analyse && with_rings)
    analyse = n_total_ != analysed_.n_total || xi_ != analysed_.xi || xj_ != analysed_.xj ||
              (our_order && (p.order != analysed_.order.order || p.n_first != analysed_.order.n_first ||
                             p.n_second != analysed_.order.n_second ||
                             p.interface_extras != analysed_.order.interface_extras));
  if (analyse) {
    if (our_order) {
      solver_->set_pivot_order(p.order);
      solver_->set_domain_split(p.n_first, p.n_second, p.interface_extras);
    }
    solver_->analyze(sys);
    analysed_.valid = true;
    analysed_with_rings_ = with_rings;
    if (with_rings && reuse_) {  // what the next solve compares with
      analysed_.n_total = n_total_;
      analysed_.xi = xi_, analysed_.xj = xj_;
      analysed_.order = std::move(p);
    } else {
      analysed_.xi.clear(), analysed_.xj.clear(), analysed_.order = {};
    }
  }
  try {
    solver_->factorize(sys);
  } catch (const std::runtime_error& e) {
    // the likeliest cause, as a hint: a viscosity range too wide for double precision, else (with
    // particles, the factorization itself failing) a near contact; a lost worker process is neither
    std::string msg = e.what();
    const auto [lo, hi] = std::minmax_element(eta_q.begin(), eta_q.end());
    const bool worker = msg.find("worker process") != std::string::npos;
    if (!worker && lo != eta_q.end() && !(*hi <= 1e12 * *lo))
      msg += fmt::format(
          " (the viscosity ranges from {:g} to {:g} in the domain: a ratio this large leaves the "
          "system singular in double precision; check the viscosities of the case)",
          *lo, *hi);
    else if (!worker && with_rings)
      msg += " (with " + std::to_string(rings->rings.size()) + " particles: a near contact?)";
    throw std::runtime_error(msg);
  }
  x_ = rhs_;
  solver_->solve(x_);
  times_.analysis += st.t_analysis - ta;
  times_.factorization += st.t_factorization - tf;
  times_.solve += st.t_solve - ts;
  for (double v : x_)
    if (!std::isfinite(v)) throw std::runtime_error("Stokes solve produced a NaN or Inf");
  return extract(x_, with_rings ? rings : nullptr);
}

std::vector<double> StokesSystem::frozen_correction(std::span<const double> eta_q, const FlowProblem& problem,
                                                    std::span<const double> x) {
  const bool with_rings = problem.rings && !problem.rings->empty();
  if (static_cast<int>(x.size()) != n_total_ || with_rings != !xi_.empty())
    throw std::logic_error(fmt::format(
        "frozen_correction: the system changed since the factorization ({} unknowns given, {} factorized; "
        "rings {} now, {} then)",
        x.size(), n_total_, with_rings ? "present" : "absent", xi_.empty() ? "absent" : "present"));
  const double t0 = now();
  std::vector<double> r(n_total_);
  fluid_residual(eta_q, problem.body_force, problem.bc, x, r);
  // the ring rows and their coupling do not depend on η: those of the last solve()
  for (int i = n_dofs_; i < n_total_; ++i) r[i] = rhs_[i];
  for (std::size_t k = 0; k < xi_.size(); ++k) {
    r[xi_[k]] -= xv_[k] * x[xj_[k]];
    if (xi_[k] != xj_[k]) r[xj_[k]] -= xv_[k] * x[xi_[k]];
  }
  times_.assembly += now() - t0;
  const double ts = solver_->stats().t_solve;
  solver_->solve(r);
  times_.solve += solver_->stats().t_solve - ts;
  for (double v : r)
    if (!std::isfinite(v)) throw std::runtime_error("Stokes solve produced a NaN or Inf");
  return r;
}

// ∫ f · φ_a over element e, added to v at the element's velocity dofs.
void StokesSystem::add_body_force(int e, const BodyForce& f, std::span<double> v) const {
  const double detJ = row_kernel(e).detJ;
  const auto nodes = grid_.element_q2_nodes(e);
  for (int q = 0; q < n_quad; ++q) {
    const double w = quad_.w[q] * detJ;
    auto fq = f.uniform;
    if (f.field) {
      const auto xy = grid_.to_physical(grid_.element_i(e), grid_.element_j(e), quad_.xi[q], quad_.eta[q]);
      const auto g = f.field(xy[0], xy[1]);
      fq[0] += g[0], fq[1] += g[1];
    }
    for (int a = 0; a < 9; ++a) {
      v[2 * nodes[a]] += w * fq[0] * N_[q][a];
      v[2 * nodes[a] + 1] += w * fq[1] * N_[q][a];
    }
  }
}

// b − A(η) x of the fluid rows without assembling A (assemble() builds each element matrix, 18 × 18
// at 9 points; here the stress at the 9 points is enough: ≈ 7× fewer flops). With x equal to the
// Dirichlet values on the fixed dofs (every iterate of the frozen Picard loop is), the free rows
// equal those of the assembled system, whose fixed columns went to its right-hand side; the fixed
// rows' residual is 0. Measured on bench-450-carreau: bench/README.md lever (k).
void StokesSystem::fluid_residual(std::span<const double> eta_q, const BodyForce& f,
                                  const VelocityConstraints& bc, std::span<const double> x,
                                  std::span<double> r) const {
  const int n_el = grid_.n_elements(), n_u = n_velocity_dofs();
  if (static_cast<int>(eta_q.size()) != n_quad * n_el)
    throw std::invalid_argument(
        fmt::format("fluid_residual: eta_q holds {} values, {} expected (9 per element, {} elements)",
                    eta_q.size(), n_quad * n_el, n_el));
  std::fill(r.begin(), r.begin() + n_dofs_, 0.0);
  auto element = [&](int e) {
    const RowKernel& R = row_kernel(e);
    const auto nodes = grid_.element_q2_nodes(e);
    std::array<double, 18> u{}, ru{};
    for (int a = 0; a < 9; ++a) u[2 * a] = x[2 * nodes[a]], u[2 * a + 1] = x[2 * nodes[a] + 1];
    for (int q = 0; q < n_quad; ++q) {
      const double we = quad_.w[q] * R.detJ * eta_q[n_quad * e + q];
      const auto &X = R.Nx[q], &Y = R.Ny[q];
      double ux = 0, uy = 0, vx = 0, vy = 0;
      for (int a = 0; a < 9; ++a) {
        ux += X[a] * u[2 * a], uy += Y[a] * u[2 * a];
        vx += X[a] * u[2 * a + 1], vy += Y[a] * u[2 * a + 1];
      }
      const double sxx = 2 * we * ux, sxy = we * (uy + vx), syy = 2 * we * vy;
      for (int a = 0; a < 9; ++a) {
        ru[2 * a] += X[a] * sxx + Y[a] * sxy;
        ru[2 * a + 1] += X[a] * sxy + Y[a] * syy;
      }
    }
    const double* p = &x[n_u + 3 * e];
    double* rp = &r[n_u + 3 * e];
    for (int k = 0; k < 3; ++k) {
      double div = 0;
      for (int l = 0; l < 18; ++l) ru[l] += R.B[k][l] * p[k], div += R.B[k][l] * u[l];
      rp[k] -= div;
    }
    if (pattern_nullspace_) rp[0] -= R.area * x[mu_dof_];
    for (int a = 0; a < 9; ++a) r[2 * nodes[a]] -= ru[2 * a], r[2 * nodes[a] + 1] -= ru[2 * a + 1];
    if (!f.empty()) add_body_force(e, f, r);
  };
  for_each_element(element);
  if (pattern_nullspace_) {
    double s = 0;
    for (int e = 0; e < n_el; ++e) s += row_kernel(e).area * x[n_u + 3 * e];
    r[mu_dof_] = -s;
  }
  for (int d = 0; d < n_u; ++d)
    if (bc.fixed[d]) r[d] = 0;
}

FlowSolution StokesSystem::extract(std::span<const double> x, RigidRings* rings) const {
  FlowSolution s;
  const int n_u = n_velocity_dofs(), n_p = n_pressure_dofs();
  s.velocity.assign(x.begin(), x.begin() + n_u);
  s.pressure.assign(x.begin() + n_u, x.begin() + n_u + n_p);
  if (rings && !rings->empty()) {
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
    if (!rings->lubrication.empty()) {  // the load includes the lubrication (a free ring's: −F_ext)
      const auto lub = lubrication_loads(*rings);
      for (std::size_t i = 0; i < rings->rings.size(); ++i)
        for (int c = 0; c < 3; ++c) rings->rings[i].load[c] += lub[i][c];
    }
  }
  return s;
}

}  // namespace moldfill::stokes
