#include "concentration/DgAdvection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fe/Elements.h"

namespace moldfill::concentration {

using mesh::Side;

BoundaryInflow uniform_inflow(double value) {
  return {[value](Side, double) { return value; }};
}
BoundaryInflow side_inflow(std::array<double, 4> per_side) {
  return {[per_side](Side side, double) { return per_side[static_cast<int>(side)]; }};
}

namespace {

constexpr int n_g = 3;  // Gauss points per direction (exact to degree 5, see the header)

struct Tables {
  std::vector<double> s, w;                           // 1D Gauss points and weights on [-1, 1]
  std::array<std::array<double, 9>, 9> q2_vol;        // Q2 values at the 3×3 volume points
  std::array<std::array<double, 4>, 9> n1, gx, gy;    // Q1 values and reference gradients there
  std::array<std::array<double, 9>, 9> q2_gx, q2_gy;  // Q2 reference gradients there
  // Q2 values at the edge points of the local edges: 0 right (ξ=1), 1 top (η=1), 2 left, 3 bottom.
  std::array<std::array<std::array<double, 9>, n_g>, 4> q2_edge;
  Tables() {
    fe::gauss_legendre(n_g, s, w);
    for (int b = 0; b < n_g; ++b)
      for (int a = 0; a < n_g; ++a) {
        const int q = a + n_g * b;
        q2_vol[q] = fe::Q2::values(s[a], s[b]);
        n1[q] = fe::Q1::values(s[a], s[b]);
        fe::Q1::gradients(s[a], s[b], gx[q], gy[q]);
        fe::Q2::gradients(s[a], s[b], q2_gx[q], q2_gy[q]);
      }
    for (int q = 0; q < n_g; ++q) {
      q2_edge[0][q] = fe::Q2::values(1, s[q]);
      q2_edge[1][q] = fe::Q2::values(s[q], 1);
      q2_edge[2][q] = fe::Q2::values(-1, s[q]);
      q2_edge[3][q] = fe::Q2::values(s[q], -1);
    }
  }
};
const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

DgAdvection::DgAdvection(const mesh::Grid& grid, Form form)
    : stage1(4 * grid.n_elements()),
      stage2(4 * grid.n_elements()),
      k(4 * grid.n_elements()),
      grid_(grid),
      V_(grid.n_elements()),
      edge_u_(grid.n_elements()),
      edge_v_(grid.n_elements()),
      form_(form) {
  constexpr double B[2][2] = {{2, -1}, {-1, 2}};
  Minv_.resize(grid.n_row_kinds());
  for (int j = 0; j < grid.n_row_kinds(); ++j) {  // kind j is row j
    const double c = 4 / (grid.hx() * grid.hy(j));
    for (int k1 = 0; k1 < 4; ++k1)
      for (int l = 0; l < 4; ++l) Minv_[j][4 * k1 + l] = c * B[k1 % 2][l % 2] * B[k1 / 2][l / 2];
  }

  const int nx = grid.nx(), ny = grid.ny();
  const bool per = grid.periodic_x();
  auto add_edge = [&](Edge& E) {
    if (E.m < 0 || E.p < 0) {
      E.boundary = static_cast<int>(boundary_.size());
      BoundaryEdge B;
      B.side = E.vertical ? (E.m < 0 ? Side::left : Side::right) : (E.m < 0 ? Side::bottom : Side::top);
      boundary_.push_back(B);
    }
    edges_.push_back(E);
  };
  // Vertical edges: column I = 0..nx between (I−1, j) and (I, j); horizontal: row J between
  // (i, J−1) and (i, J).
  for (int j = 0; j < ny; ++j)
    for (int I = per ? 1 : 0; I <= nx; ++I) {
      Edge E;
      E.vertical = true;
      E.m = I > 0 ? grid.element(I - 1, j) : -1;
      E.p = I < nx ? grid.element(I, j) : (per ? grid.element(0, j) : -1);
      E.lm = {1, 3};
      E.lp = {0, 2};
      add_edge(E);
    }
  for (int J = 0; J <= ny; ++J)
    for (int i = 0; i < nx; ++i) {
      Edge E;
      E.vertical = false;
      E.m = J > 0 ? grid.element(i, J - 1) : -1;
      E.p = J < ny ? grid.element(i, J) : -1;
      E.lm = {2, 3};
      E.lp = {0, 1};
      add_edge(E);
    }
}

void DgAdvection::set_velocity(std::span<const double> velocity) {
  const auto& T = tables();
  const double hx = grid_.hx();
  if (velocity.size() != 2 * static_cast<size_t>(grid_.n_q2_nodes()))
    throw std::invalid_argument("transport: velocity has " + std::to_string(velocity.size()) +
                                " values, the grid needs " + std::to_string(2 * grid_.n_q2_nodes()));
  const auto U = velocity;
  double rate = 0;
  // hy: the row's height (on a horizontal edge between rows, the smaller of the two)
  auto track = [&](double u, double v, double hy) {
    rate = std::max(rate, std::abs(u) / hx + std::abs(v) / hy);
  };

  // Volume: V[k][l] = Σ_q ω_q J f_l (u ∂x w_k + v ∂y w_k) at the 3×3 points; with
  // Form::mean_conservative also + Σ_q ω_q J (w_k − 1/4) f_l ∇·u (w̄_k = 1/4 for every Q1 node).
  // The extra integrand has degree 1+1+1 = 3 in each direction: 3-point Gauss is exact.
  const bool advective = form_ == Form::mean_conservative;
  for (int e = 0; e < grid_.n_elements(); ++e) {
    const double hy = grid_.hy(grid_.element_j(e)), J = 0.25 * hx * hy;
    const double cx = 2 / hx, cy = 2 / hy;
    const auto nodes = grid_.element_q2_nodes(e);
    double ua[9], va[9], V[16] = {};
    for (int a = 0; a < 9; ++a) {
      ua[a] = U[2 * nodes[a]];
      va[a] = U[2 * nodes[a] + 1];
    }
    for (int q = 0; q < n_g * n_g; ++q) {
      double u = 0, v = 0;
      for (int a = 0; a < 9; ++a) {
        u += T.q2_vol[q][a] * ua[a];
        v += T.q2_vol[q][a] * va[a];
      }
      track(u, v, hy);
      const double wq = T.w[q % n_g] * T.w[q / n_g] * J;
      double div = 0;
      if (advective)
        for (int a = 0; a < 9; ++a) div += cx * T.q2_gx[q][a] * ua[a] + cy * T.q2_gy[q][a] * va[a];
      for (int k1 = 0; k1 < 4; ++k1) {
        double uw = wq * (u * cx * T.gx[q][k1] + v * cy * T.gy[q][k1]);
        if (advective) uw += wq * (T.n1[q][k1] - 0.25) * div;
        for (int l = 0; l < 4; ++l) V[4 * k1 + l] += uw * T.n1[q][l];
      }
    }
    std::copy(V, V + 16, V_[e].begin());
  }

  // Edges: u·n at the 3 Gauss points, evaluated in whichever neighbour exists (u is continuous).
  std::fill(edge_u_.begin(), edge_u_.end(), 0.0);
  std::fill(edge_v_.begin(), edge_v_.end(), 0.0);
  for (auto& E : edges_) {
    const int e = E.m >= 0 ? E.m : E.p;
    const int local = (E.vertical ? 0 : 1) + (E.m >= 0 ? 0 : 2);
    const auto nodes = grid_.element_q2_nodes(e);
    const double hy = grid_.hy(grid_.element_j(e));
    const double hy_track = E.m >= 0 && E.p >= 0 ? std::min(hy, grid_.hy(grid_.element_j(E.p))) : hy;
    const double len = E.vertical ? hy : hx;
    BoundaryEdge* B = E.boundary >= 0 ? &boundary_[E.boundary] : nullptr;
    // Position of the edge start along its side's coordinate.
    const auto c0 = grid_.element_center(e);
    const double s0 = E.vertical ? c0[1] - 0.5 * hy : c0[0] - 0.5 * hx;
    for (auto* M : {&E.P, &E.N})
      for (auto& row : *M) row[0] = row[1] = 0;
    for (int q = 0; q < n_g; ++q) {
      double u = 0, v = 0;
      for (int a = 0; a < 9; ++a) {
        u += T.q2_edge[local][q][a] * U[2 * nodes[a]];
        v += T.q2_edge[local][q][a] * U[2 * nodes[a] + 1];
      }
      track(u, v, hy_track);
      const double un = E.vertical ? u : v, wq = 0.5 * len * T.w[q];
      auto& edge_max = E.vertical ? edge_u_ : edge_v_;
      for (const int side_el : {E.m, E.p})
        if (side_el >= 0) edge_max[side_el] = std::max(edge_max[side_el], std::abs(un));
      const double l[2] = {0.5 * (1 - T.s[q]), 0.5 * (1 + T.s[q])};
      const double up = std::max(un, 0.0) * wq, dn = std::min(un, 0.0) * wq;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          E.P[a][b] += up * l[a] * l[b];
          E.N[a][b] += dn * l[a] * l[b];
        }
      if (B) {
        B->s[q] = s0 + 0.5 * len * (1 + T.s[q]);
        for (int a = 0; a < 2; ++a) B->w[q][a] = (E.m < 0 ? up : dn) * l[a];
      }
    }
  }
  cfl_rate_ = rate;
  bound_rate_ = 0;
  for (int e = 0; e < grid_.n_elements(); ++e)
    bound_rate_ = std::max(bound_rate_, edge_u_[e] / hx + edge_v_[e] / grid_.hy(grid_.element_j(e)));
  ++velocity_version_;
}

InflowFlux DgAdvection::inflow_flux(const BoundaryInflow& inflow) const {
  if (velocity_version_ < 0) throw std::logic_error("transport: inflow_flux before set_velocity");
  if (!inflow.value) throw std::invalid_argument("transport: BoundaryInflow without a value function");
  InflowFlux r;
  r.velocity_version = velocity_version_;
  r.edge.assign(boundary_.size(), {0.0, 0.0});
  for (size_t b = 0; b < boundary_.size(); ++b) {
    const auto& B = boundary_[b];
    for (int q = 0; q < n_g; ++q) {
      const double f_ext = inflow.value(B.side, B.s[q]);
      for (int a = 0; a < 2; ++a) r.edge[b][a] += B.w[q][a] * f_ext;
    }
  }
  return r;
}

void DgAdvection::rhs(std::span<const double> field, const InflowFlux& inflow, std::span<double> L,
                      SideFluxes* flux) const {
  const int n_el = grid_.n_elements();
  if (field.size() != static_cast<size_t>(4 * n_el) || L.size() != field.size())
    throw std::invalid_argument("transport: the field has " + std::to_string(field.size()) + " values (L " +
                                std::to_string(L.size()) + "), the grid needs " + std::to_string(4 * n_el));
  if (inflow.velocity_version != velocity_version_ || inflow.edge.size() != boundary_.size())
    throw std::invalid_argument("transport: the InflowFlux was made for another velocity (version " +
                                std::to_string(inflow.velocity_version) + ", now " +
                                std::to_string(velocity_version_) + ")");
  // r = ∫ f u·∇w (volume) − ∮ F̂ w (edges), then L = M⁻¹ r per element.
  for (int e = 0; e < n_el; ++e) {
    const auto& V = V_[e];
    const double* f = &field[4 * e];
    for (int k1 = 0; k1 < 4; ++k1)
      L[4 * e + k1] = V[4 * k1] * f[0] + V[4 * k1 + 1] * f[1] + V[4 * k1 + 2] * f[2] + V[4 * k1 + 3] * f[3];
  }
  for (const auto& E : edges_) {
    // F[a] = ∫ (u·n) f↑ ℓa: the P part takes f from m, the N part from p (or f_ext outside).
    const std::array<double, 2> ext = E.boundary >= 0 ? inflow.edge[E.boundary] : std::array<double, 2>{};
    double F[2], Fm[2] = {ext[0], ext[1]}, Fp[2] = {ext[0], ext[1]};
    if (E.m >= 0) {
      const double a0 = field[4 * E.m + E.lm[0]], a1 = field[4 * E.m + E.lm[1]];
      Fm[0] = E.P[0][0] * a0 + E.P[0][1] * a1;
      Fm[1] = E.P[1][0] * a0 + E.P[1][1] * a1;
    }
    if (E.p >= 0) {
      const double b0 = field[4 * E.p + E.lp[0]], b1 = field[4 * E.p + E.lp[1]];
      Fp[0] = E.N[0][0] * b0 + E.N[0][1] * b1;
      Fp[1] = E.N[1][0] * b0 + E.N[1][1] * b1;
    }
    F[0] = Fm[0] + Fp[0];
    F[1] = Fm[1] + Fp[1];
    if (E.m >= 0) {
      L[4 * E.m + E.lm[0]] -= F[0];
      L[4 * E.m + E.lm[1]] -= F[1];
    }
    if (E.p >= 0) {
      L[4 * E.p + E.lp[0]] += F[0];
      L[4 * E.p + E.lp[1]] += F[1];
    }
    if (flux && E.p < 0) {  // right/top: outward normal = +n
      const int s = static_cast<int>(E.vertical ? Side::right : Side::top);
      flux->out[s] += Fm[0] + Fm[1];
      flux->in[s] -= Fp[0] + Fp[1];
    } else if (flux && E.m < 0) {  // left/bottom: outward normal = −n
      const int s = static_cast<int>(E.vertical ? Side::left : Side::bottom);
      flux->out[s] -= Fp[0] + Fp[1];
      flux->in[s] += Fm[0] + Fm[1];
    }
  }
  for (int e = 0; e < n_el; ++e) {
    double* r = &L[4 * e];
    const double r0 = r[0], r1 = r[1], r2 = r[2], r3 = r[3];
    const auto& Minv = Minv_[grid_.row_kind(grid_.element_j(e))];
    for (int k1 = 0; k1 < 4; ++k1)
      r[k1] = Minv[4 * k1] * r0 + Minv[4 * k1 + 1] * r1 + Minv[4 * k1 + 2] * r2 + Minv[4 * k1 + 3] * r3;
  }
}

double DgAdvection::stable_dt() const {
  return cfl_rate_ > 0 ? cfl_factor / (3 * cfl_rate_) : std::numeric_limits<double>::infinity();
}

double DgAdvection::bound_dt() const {
  return bound_rate_ > 0 ? 1 / (2 * bound_rate_) : std::numeric_limits<double>::infinity();
}

}  // namespace moldfill::concentration
