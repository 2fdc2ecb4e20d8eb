#include "stokes/StokesSystem.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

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
    throw std::invalid_argument(
        fmt::format("assemble: eta_q holds {} values, {} expected (9 per element, {} elements)", eta_q.size(),
                    n_quad * n_el, n_el));
  A_.set_zero();
  std::fill(rhs_.begin(), rhs_.end(), 0.0);

  auto vals = A_.values();
  const double detJ = 0.25 * grid_.hx() * grid_.hy();
  const double area = grid_.hx() * grid_.hy();
  auto element = [&](int e) {
    std::array<double, n_local * n_local> K{};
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
    if (!f.empty()) add_body_force(e, f, rhs_);
    if (pattern_nullspace_) vals[mu_pos_[e]] = area;  // Σ_e |K| p_e0 = 0: mean-zero pressure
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
}

// Geometric nested dissection of the regular grid, with the saddle-point structure in mind.
// A subdomain of elements is cut in two across its longer side by a line of Q2 nodes (the
// separator), recursively down to single elements. Pivot order: each element's interior (its
// centre node, then the pressure moments ψ_x, ψ_y, which couple to the centre node: an invertible
// 4 × 4 block), then up the tree each separator's velocity dofs followed by the zero-diagonal dofs
// that couple to them: the mean pressure ψ_1 and the multipliers λ_k of the elements next to it,
// and the (U, V, ω) of the rings whose points straddle it. Every zero-diagonal pivot thus comes
// after velocity dofs it couples to, so MUMPS meets few zero pivots (few delayed pivots), and the
// fronts are the few large, dense ones of nested dissection (good BLAS-3 rates).
std::vector<int> StokesSystem::nested_dissection(const RigidRings* rr, TopSplit* top_split) const {
  const int n_u = n_velocity_dofs();
  std::vector<int> order;
  order.reserve(n_total_);
  // points by element, rings by their element bounding box
  const int n_el = grid_.n_elements();
  std::vector<int> pt_start(n_el + 1, 0), pt_list;
  struct Box {
    int i0, i1, j0, j1, ring;
  };
  std::vector<Box> boxes;
  if (rr) {
    for (int e : point_element_)
      if (e >= 0) ++pt_start[e + 1];
    for (int e = 0; e < n_el; ++e) pt_start[e + 1] += pt_start[e];
    pt_list.resize(pt_start[n_el]);
    std::vector<int> fill(pt_start.begin(), pt_start.end() - 1);
    for (std::size_t k = 0; k < point_element_.size(); ++k)
      if (point_element_[k] >= 0) pt_list[fill[point_element_[k]]++] = static_cast<int>(k);
    for (std::size_t i = 0; i < rr->rings.size(); ++i) {
      if (ring_dof_[i] < 0) continue;
      Box b{grid_.nx(), -1, grid_.ny(), -1, static_cast<int>(i)};
      const Ring& r = rr->rings[i];
      for (int k = r.first_point; k < r.first_point + r.n_points; ++k) {
        const int e = point_element_[k];
        if (e < 0) continue;
        b.i0 = std::min(b.i0, grid_.element_i(e)), b.i1 = std::max(b.i1, grid_.element_i(e));
        b.j0 = std::min(b.j0, grid_.element_j(e)), b.j1 = std::max(b.j1, grid_.element_j(e));
      }
      if (b.i1 < 0) b = {0, grid_.nx() - 1, 0, grid_.ny() - 1, b.ring};
      boxes.push_back(b);
    }
  }
  auto emit_nodes = [&](int I0, int I1, int J0, int J1) {
    for (int J = J0; J <= J1; ++J)
      for (int I = I0; I <= I1; ++I) {
        const int n = grid_.q2_node(I, J);
        order.push_back(2 * n), order.push_back(2 * n + 1);
      }
  };
  auto emit_zero_diagonal = [&](int e) {
    order.push_back(n_u + 3 * e);
    for (int q = pt_start[e]; q < pt_start[e + 1]; ++q)
      order.push_back(point_dof_[pt_list[q]]), order.push_back(point_dof_[pt_list[q]] + 1);
  };
  // elements [i0, i1) × [j0, j1), owning the nodes [I0, I1] × [J0, J1]; rings: boxes inside it
  // returns the rings inside a single element (smaller than it): their (U, V, ω) go after the
  // parent separator's zero-diagonal dofs, which include their points' multipliers
  auto rec = [&](auto&& self, int i0, int i1, int j0, int j1, int I0, int I1, int J0, int J1,
                 std::vector<Box> inside) -> std::vector<Box> {
    if (i1 - i0 == 1 && j1 - j0 == 1) {
      emit_nodes(I0, I1, J0, J1);
      const int e = grid_.element(i0, j0);
      order.push_back(n_u + 3 * e + 1), order.push_back(n_u + 3 * e + 2);
      return inside;
    }
    const bool cut_x = (i1 - i0) * grid_.hx() >= (j1 - j0) * grid_.hy() && i1 - i0 > 1 ? true : j1 - j0 == 1;
    const int k = cut_x ? (i0 + i1) / 2 : (j0 + j1) / 2;
    std::vector<Box> lo, hi, here;
    for (const Box& b : inside) {
      const int a0 = cut_x ? b.i0 : b.j0, a1 = cut_x ? b.i1 : b.j1;
      (a1 < k ? lo : a0 >= k ? hi : here).push_back(b);
    }
    const bool top = i0 == 0 && j0 == 0 && i1 == grid_.nx() && j1 == grid_.ny();
    std::size_t after_first = 0;
    std::vector<Box> small_lo, small_hi;
    if (cut_x) {
      small_lo = self(self, i0, k, j0, j1, I0, 2 * k - 1, J0, J1, std::move(lo));
      after_first = order.size();
      small_hi = self(self, k, i1, j0, j1, 2 * k + 1, I1, J0, J1, std::move(hi));
    } else {
      small_lo = self(self, i0, i1, j0, k, I0, I1, J0, 2 * k - 1, std::move(lo));
      after_first = order.size();
      small_hi = self(self, i0, i1, k, j1, I0, I1, 2 * k + 1, J1, std::move(hi));
    }
    here.insert(here.end(), small_lo.begin(), small_lo.end());
    here.insert(here.end(), small_hi.begin(), small_hi.end());
    // the two halves of the top level couple only through what follows (DirectSolver::set_domain_split)
    if (top && top_split) {
      top_split->n_first = static_cast<int>(after_first);
      top_split->n_second = static_cast<int>(order.size() - after_first);
      top_split->adjacent.clear();
      if (cut_x)
        for (int j = j0; j < j1; ++j)
          top_split->adjacent.push_back(grid_.element(k - 1, j)),
              top_split->adjacent.push_back(grid_.element(k, j));
      else
        for (int i = i0; i < i1; ++i)
          top_split->adjacent.push_back(grid_.element(i, k - 1)),
              top_split->adjacent.push_back(grid_.element(i, k));
    }
    if (cut_x)
      emit_nodes(2 * k, 2 * k, J0, J1);
    else
      emit_nodes(I0, I1, 2 * k, 2 * k);
    // zero-diagonal dofs of child leaves (single elements) next to this separator
    if (cut_x) {
      if (k - i0 == 1 && j1 - j0 == 1) emit_zero_diagonal(grid_.element(i0, j0));
      if (i1 - k == 1 && j1 - j0 == 1) emit_zero_diagonal(grid_.element(k, j0));
    } else {
      if (j1 - j0 >= 1 && k - j0 == 1 && i1 - i0 == 1) emit_zero_diagonal(grid_.element(i0, j0));
      if (j1 - k == 1 && i1 - i0 == 1) emit_zero_diagonal(grid_.element(i0, k));
    }
    for (const Box& b : here)
      for (int c = 0; c < 3; ++c) order.push_back(ring_dof_[b.ring] + c);
    return {};
  };
  const std::vector<Box> single =
      rec(rec, 0, grid_.nx(), 0, grid_.ny(), 0, grid_.n_q2_cols() - 1, 0, grid_.n_q2_rows() - 1, boxes);
  if (grid_.nx() == 1 && grid_.ny() == 1) emit_zero_diagonal(0);
  for (const Box& b : single)  // a 1 × 1 grid
    for (int c = 0; c < 3; ++c) order.push_back(ring_dof_[b.ring] + c);
  if (mu_dof_ >= 0) order.push_back(mu_dof_);
  if (static_cast<int>(order.size()) != n_total_)
    throw std::logic_error("nested_dissection: " + std::to_string(order.size()) + " pivots for " +
                           std::to_string(n_total_) + " dofs");
  return order;
}

// Dofs of the two halves that must join the interface of the two-subdomain solver
// (DirectSolver::set_domain_split): one mean pressure ψ_1 of each half (a half enclosed by
// Dirichlet walls and the separator has a constant-pressure null space of its own) and the
// multipliers of the points in the elements next to the separator (their rows restricted to a
// half lose the separator's velocity weights and can vanish for a point near it), and the
// (U, V, ω) of those points' rings (else a ring could keep fewer than two multipliers in its half).
std::vector<int> StokesSystem::interface_extras(const TopSplit& split, const RigidRings* rr) const {
  std::vector<int> extra;
  if (split.adjacent.size() < 2) return extra;
  extra.push_back(n_velocity_dofs() + 3 * split.adjacent[0]);
  extra.push_back(n_velocity_dofs() + 3 * split.adjacent[1]);
  if (!rr) return extra;
  std::vector<char> next_to(grid_.n_elements(), 0), ring_added(rr->rings.size(), 0);
  for (int e : split.adjacent) next_to[e] = 1;
  for (std::size_t k = 0; k < point_element_.size(); ++k)
    if (point_dof_[k] >= 0 && point_element_[k] >= 0 && next_to[point_element_[k]]) {
      extra.push_back(point_dof_[k]), extra.push_back(point_dof_[k] + 1);
      const int i = rr->points[k].particle;
      if (!ring_added[i] && ring_dof_[i] >= 0)
        for (int c = 0; c < 3; ++c) extra.push_back(ring_dof_[i] + c);
      ring_added[i] = 1;
    }
  return extra;
}

bool StokesSystem::prepare(std::span<const double> eta_q, const BodyForce& f, const VelocityConstraints& bc,
                           SolveTimes& times, RigidRings* rings) {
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
  times.assembly += now() - t0;
  return with_rings;
}

FlowSolution StokesSystem::solve(std::span<const double> eta_q, const BodyForce& f,
                                 const VelocityConstraints& bc, SolveTimes& times, RigidRings* rings) {
  const bool with_rings = prepare(eta_q, f, bc, times, rings);
  const linalg::SystemView sys = assembled();
  const auto& st = solver_->stats();
  const double ta = st.t_analysis, tf = st.t_factorization, ts = st.t_solve;
  // The fluid-only pattern is analysed once (with reuse); particle rows change the pattern every
  // step (see bench/README.md for the fixed-window superset pattern we did not adopt).
  if (!reuse_ || !analysed_ || with_rings || analysed_with_rings_) {
    if (backend_ == linalg::Backend::mumps && mumps_ordering_ < 0) {
      TopSplit split;
      solver_->set_pivot_order(nested_dissection(with_rings ? rings : nullptr, &split));
      solver_->set_domain_split(split.n_first, split.n_second,
                                interface_extras(split, with_rings ? rings : nullptr));
    }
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
  x_ = rhs_;
  solver_->solve(x_);
  times.analysis += st.t_analysis - ta;
  times.factorization += st.t_factorization - tf;
  times.solve += st.t_solve - ts;
  for (double v : x_)
    if (!std::isfinite(v)) throw std::runtime_error("Stokes solve produced a NaN or Inf");
  return extract(x_, with_rings ? rings : nullptr);
}

std::vector<double> StokesSystem::frozen_correction(std::span<const double> eta_q, const BodyForce& f,
                                                    const VelocityConstraints& bc, SolveTimes& times,
                                                    RigidRings* rings, std::span<const double> x) {
  const bool with_rings = rings && !rings->empty();
  if (static_cast<int>(x.size()) != n_total_ || with_rings != !xi_.empty())
    throw std::logic_error(fmt::format(
        "frozen_correction: the system changed since the factorization ({} unknowns given, {} factorized; "
        "rings {} now, {} then)",
        x.size(), n_total_, with_rings ? "present" : "absent", xi_.empty() ? "absent" : "present"));
  const double t0 = now();
  std::vector<double> r(n_total_);
  fluid_residual(eta_q, f, bc, x, r);
  // the ring rows and their coupling do not depend on η: those of the last solve()
  for (int i = n_dofs_; i < n_total_; ++i) r[i] = rhs_[i];
  for (std::size_t k = 0; k < xi_.size(); ++k) {
    r[xi_[k]] -= xv_[k] * x[xj_[k]];
    if (xi_[k] != xj_[k]) r[xj_[k]] -= xv_[k] * x[xi_[k]];
  }
  times.assembly += now() - t0;
  const double ts = solver_->stats().t_solve;
  solver_->solve(r);
  times.solve += solver_->stats().t_solve - ts;
  for (double v : r)
    if (!std::isfinite(v)) throw std::runtime_error("Stokes solve produced a NaN or Inf");
  return r;
}

// ∫ f · φ_a over element e, added to v at the element's velocity dofs.
void StokesSystem::add_body_force(int e, const BodyForce& f, std::span<double> v) const {
  const double detJ = 0.25 * grid_.hx() * grid_.hy();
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
  const double detJ = 0.25 * grid_.hx() * grid_.hy();
  const double area = grid_.hx() * grid_.hy();
  auto element = [&](int e) {
    const auto nodes = grid_.element_q2_nodes(e);
    std::array<double, 18> u{}, ru{};
    for (int a = 0; a < 9; ++a) u[2 * a] = x[2 * nodes[a]], u[2 * a + 1] = x[2 * nodes[a] + 1];
    for (int q = 0; q < n_quad; ++q) {
      const double we = quad_.w[q] * detJ * eta_q[n_quad * e + q];
      const auto &X = Nx_[q], &Y = Ny_[q];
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
      for (int l = 0; l < 18; ++l) ru[l] += B_[k][l] * p[k], div += B_[k][l] * u[l];
      rp[k] -= div;
    }
    if (pattern_nullspace_) rp[0] -= area * x[mu_dof_];
    for (int a = 0; a < 9; ++a) r[2 * nodes[a]] -= ru[2 * a], r[2 * nodes[a] + 1] -= ru[2 * a + 1];
    if (!f.empty()) add_body_force(e, f, r);
  };
  for_each_element(element);
  if (pattern_nullspace_) {
    double s = 0;
    for (int e = 0; e < n_el; ++e) s += area * x[n_u + 3 * e];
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
  // the shape-function gradients at the quadrature points, scaled as evaluate() does (same
  // arithmetic, so the same γ̇ to the bit, without evaluate()'s shape functions per point)
  std::array<std::array<double, 9>, n_quad> GX{}, GY{};
  const double jx = 2 / grid.hx(), jy = 2 / grid.hy();
  for (int q = 0; q < n_quad; ++q) {
    std::array<double, 9> gx{}, gy{};
    fe::Q2::gradients(quad.xi[q], quad.eta[q], gx, gy);
    for (int a = 0; a < 9; ++a) GX[q][a] = jx * gx[a], GY[q][a] = jy * gy[a];
  }
  auto elements = [&](int e0, int e1) {
    for (int e = e0; e < e1; ++e) {
      std::array<double, 9> ua{}, va{};
      if (!newtonian && have_u) {
        const auto nodes = grid.element_q2_nodes(e);
        for (int a = 0; a < 9; ++a)
          ua[a] = flow.velocity[2 * nodes[a]], va[a] = flow.velocity[2 * nodes[a] + 1];
      }
      for (int q = 0; q < n_quad; ++q) {
        double ef = eta_const;
        if (!newtonian) {
          PointValue r;
          if (have_u)
            for (int a = 0; a < 9; ++a) {
              r.dudx += GX[q][a] * ua[a];
              r.dudy += GY[q][a] * ua[a];
              r.dvdx += GX[q][a] * va[a];
              r.dvdy += GY[q][a] * va[a];
            }
          ef = rheology::fluid_viscosity(fluid, r.shear_rate());
        }
        double ph = 1;
        if (!phi.empty()) {
          ph = 0;
          for (int k = 0; k < 4; ++k) ph += Q1v[q][k] * phi[4 * e + k];
        }
        eta[n_quad * e + q] = rheology::mixture_viscosity(ef, eta_air, ph);
      }
    }
  };
  if (linalg::thread_count() >= 2 && !newtonian && n_el >= 1000) {  // independent elements
    std::thread first([&] { elements(0, n_el / 2); });
    elements(n_el / 2, n_el);
    first.join();
  } else {
    elements(0, n_el);
  }
  return eta;
}

namespace {
double velocity_change2(const std::vector<double>& a, const std::vector<double>& b) {
  double d2 = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double prev = b.empty() ? 0.0 : b[k];
    d2 += (a[k] - prev) * (a[k] - prev);
  }
  return d2;
}
double norm2(std::span<const double> a) {
  double n2 = 0;
  for (double v : a) n2 += v * v;
  return n2;
}
}  // namespace

FlowSolution solve_flow(StokesSystem& system, const rheology::FluidModel& fluid, double eta_air,
                        std::span<const double> phi, const BodyForce& f, const VelocityConstraints& bc,
                        const FlowSolution& initial, const PicardOptions& options, SolveTimes& times,
                        RigidRings* rings) {
  if (rings) {
    const auto t0 = std::chrono::steady_clock::now();
    drop_redundant_points(system.grid(), bc, *rings);
    times.rank_rule += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const bool newtonian = rheology::is_newtonian(fluid);
  const double tol2 = options.tol * options.tol;
  auto fail = [&] {
    return std::runtime_error(
        "Picard iteration did not converge in " + std::to_string(options.max_iter) +
        " iterations (solver.picard_max_iter) to solver.picard_tol = " + fmt::format("{:g}", options.tol));
  };
  FlowSolution u = initial;
  if (newtonian || !options.reuse) {  // plain Picard: a factorization per iteration
    for (int it = 1; it <= options.max_iter; ++it) {
      const auto eta = quadrature_viscosity(system.grid(), fluid, eta_air, phi, u);
      FlowSolution next = system.solve(eta, f, bc, times, rings);
      times.iterations = it;
      if (newtonian) return next;
      const double d2 = velocity_change2(next.velocity, u.velocity);
      u = std::move(next);
      if (d2 <= tol2 * norm2(u.velocity)) return u;
    }
    throw fail();
  }
  // Reuse within the step: the factorization M of the first Picard matrix preconditions the
  // rest. Fixed point x = g(x) = x + M⁻¹(b − A(η(x)) x) (the Picard fixed point), accelerated by
  // Anderson mixing over the last few iterates; one solve with M per iteration instead of a
  // factorization. Stops, as plain Picard does, when the update M⁻¹r of the velocity is below
  // picard_tol relative; refactorizes at the current iterate if the mixing stalls. Measured on
  // bench-450-carreau: see bench/README.md. Nothing here outlives the step.
  constexpr int depth = 5, stall = 12;
  const int n_u = system.n_velocity_dofs();
  int it = 1;
  auto eta = quadrature_viscosity(system.grid(), fluid, eta_air, phi, u);
  FlowSolution next = system.solve(eta, f, bc, times, rings);
  times.iterations = it;
  {
    const double d2 = velocity_change2(next.velocity, u.velocity);
    u = std::move(next);
    if (d2 <= tol2 * norm2(u.velocity)) return u;
  }
  std::vector<double> x = system.last_solution();
  std::vector<std::vector<double>> dF, dG;
  std::vector<double> f_prev, g_prev;
  int since_factor = 0;
  while (++it <= options.max_iter) {
    times.iterations = it;
    eta = quadrature_viscosity(system.grid(), fluid, eta_air, phi, u);
    if (since_factor >= stall) {  // the mixing stalls: a fresh factorization at this iterate
      u = system.solve(eta, f, bc, times, rings);
      x = system.last_solution();
      dF.clear(), dG.clear(), f_prev.clear(), g_prev.clear();
      since_factor = 0;
      continue;
    }
    ++since_factor;
    std::vector<double> fk = system.frozen_correction(eta, f, bc, times, rings, x);
    std::vector<double> gk(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) gk[i] = x[i] + fk[i];
    const double d2 = norm2(std::span<const double>(fk).first(n_u));
    if (d2 <= tol2 * norm2(std::span<const double>(gk).first(n_u))) {
      u = system.extract(gk, rings);
      return u;
    }
    if (!f_prev.empty()) {
      std::vector<double> df(x.size()), dg(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) df[i] = fk[i] - f_prev[i], dg[i] = gk[i] - g_prev[i];
      dF.push_back(std::move(df)), dG.push_back(std::move(dg));
      if (static_cast<int>(dF.size()) > depth) dF.erase(dF.begin()), dG.erase(dG.begin());
    }
    f_prev = fk, g_prev = gk;
    x = gk;
    if (!dF.empty()) {  // γ = argmin ‖f_k − ΔF γ‖ (normal equations: no n × m copy), x = g_k − ΔG γ
      const auto m = static_cast<Eigen::Index>(dF.size());
      Eigen::MatrixXd G(m, m);
      Eigen::VectorXd h(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        h(a) = std::inner_product(dF[a].begin(), dF[a].end(), fk.begin(), 0.0);
        for (Eigen::Index b = 0; b <= a; ++b)
          G(a, b) = G(b, a) = std::inner_product(dF[a].begin(), dF[a].end(), dF[b].begin(), 0.0);
      }
      const Eigen::VectorXd gamma = G.colPivHouseholderQr().solve(h);
      for (Eigen::Index c = 0; c < m; ++c)
        for (std::size_t i = 0; i < x.size(); ++i) x[i] -= gamma(c) * dG[c][i];
    }
    u = system.extract(x, rings);
  }
  throw fail();
}

}  // namespace moldfill::stokes
