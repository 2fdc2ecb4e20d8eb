#include "thermal/energy.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fe/Elements.h"

namespace moldfill::thermal {

EnergyBudget& EnergyBudget::operator+=(const EnergyBudget& o) {
  advected += o.advected, diffused += o.diffused, heating += o.heating, capacity += o.capacity;
  for (int s = 0; s < 4; ++s) diffused_side[s] += o.diffused_side[s];
  return *this;
}

double capacity_integral(const Materials& mat, std::span<const double> theta) {
  const auto& g = mat.grid();
  static const fe::QuadratureRule Q = fe::gauss_square(3);
  double sum = 0;
  for (int e = 0; e < g.n_elements(); ++e) {
    const double J = 0.25 * g.hx() * g.hy(g.element_j(e));
    for (int q = 0; q < Q.size(); ++q) {
      const auto N = fe::Q1::values(Q.xi[q], Q.eta[q]);
      double th = 0;
      for (int k = 0; k < 4; ++k) th += N[k] * theta[4 * e + k];
      sum += Q.w[q] * J * mat.capacity_conductivity(e, Q.xi[q], Q.eta[q])[0] * th;
    }
  }
  return sum;
}

std::vector<double> heating_density(const Materials& mat, std::span<const double> dissipation_q) {
  const auto& g = mat.grid();
  static const fe::QuadratureRule Q = fe::gauss_square(3);
  std::vector<double> s(dissipation_q.begin(), dissipation_q.end());
  for (int e = 0; e < g.n_elements(); ++e) {
    const auto c = g.element_center(e);
    const double hy = g.hy(g.element_j(e));
    for (int q = 0; q < Q.size(); ++q)
      if (mat.in_disk(e, c[0] + 0.5 * Q.xi[q] * g.hx(), c[1] + 0.5 * Q.eta[q] * hy)) s[9 * e + q] = 0;
  }
  return s;
}

concentration::Bounds theta_bounds(const ThermalSpec& spec) {
  return {0.0, spec.brinkman > 0 ? std::numeric_limits<double>::infinity() : 1.0};
}

std::vector<double> initial_theta(const mesh::Grid& grid, std::span<const double> phi0,
                                  const ThermalSpec& spec) {
  std::vector<double> theta(4 * grid.n_elements(), 1.0);
  for (std::size_t k = 0; k < phi0.size(); ++k) theta[k] = phi0[k] + (1 - phi0[k]) * spec.air_initial;
  return theta;
}

double disk_mean(const mesh::Grid& grid, std::span<const double> theta, double x, double y, double R) {
  constexpr int n_r = 8, n_a = 16;
  double sum = 0;
  for (int k = 0; k < n_r; ++k) {
    const double r = R * std::sqrt((k + 0.5) / n_r);
    for (int m = 0; m < n_a; ++m) {
      const double a = 2 * 3.14159265358979323846 * (m + 0.5 * (k % 2)) / n_a;
      double px = x + r * std::cos(a), py = std::clamp(y + r * std::sin(a), 0.0, grid.height());
      px = grid.periodic_x() ? grid.wrap_x(px) : std::clamp(px, 0.0, grid.length());
      const auto loc = grid.locate(px, py);
      const auto N = fe::Q1::values(loc.xi, loc.eta);
      const int e = grid.element(loc.i, loc.j);
      for (int q = 0; q < 4; ++q) sum += N[q] * theta[4 * e + q];
    }
  }
  return sum / (n_r * n_a);
}

namespace {
double integral(const mesh::Grid& g, std::span<const double> f) { return concentration::fluid_volume(g, f); }
}  // namespace

EnergyStep advance_energy(concentration::DgAdvection& op, const concentration::InflowFlux& inflow,
                          EnergyOperator& diffusion, const Materials& mat_old, const Materials& mat_new,
                          const WallCondition& wall, const ThermalSpec& spec,
                          std::span<const double> dissipation_q, std::span<double> theta, double dt) {
  const auto& g = diffusion.grid();
  EnergyStep r;
  const double E_old = capacity_integral(mat_old, theta), I_old = integral(g, theta);
  // 1. transport (the limiter also brings θⁿ into the bounds first: the cell means are kept)
  r.transport = concentration::advance_field(op, inflow, theta, dt, theta_bounds(spec));
  const double I_star = integral(g, theta);
  r.budget.advected = I_star - I_old;
  // 2. implicit diffusion and heating with the materials of tⁿ⁺¹
  diffusion.assemble(mat_new, wall, spec.peclet, dt);
  const double E_star = diffusion.capacity_integral(theta);
  std::vector<double> b(theta.size());
  diffusion.mass_times(theta, b);
  const auto& gd = diffusion.dirichlet_rhs();
  for (std::size_t k = 0; k < b.size(); ++k) b[k] = b[k] / dt + gd[k];
  if (spec.brinkman > 0 && !dissipation_q.empty()) {
    const auto s = heating_density(mat_new, dissipation_q);
    std::vector<double> src(theta.size(), 0.0);
    diffusion.add_source(s, spec.brinkman / spec.peclet, src);
    double total = 0;
    for (std::size_t k = 0; k < b.size(); ++k) b[k] += src[k], total += src[k];
    r.budget.heating = dt * total;
  }
  diffusion.solve(b, theta);  // from θ*
  std::copy(b.begin(), b.end(), theta.begin());
  const auto in = diffusion.boundary_inflow(theta);
  for (int s = 0; s < 4; ++s) r.budget.diffused_side[s] = dt * in[s], r.budget.diffused += dt * in[s];
  // the implicit step is not bound-preserving (SIPG undershoots next to a cold wall): the limiter
  // once more, cell means kept; its change of ∫c*θ, ∫(c* − 1)Δθ, joins the capacity term
  const double E_solved = diffusion.capacity_integral(theta);
  r.transport.n_limited += concentration::scale_to_bounds(theta, theta_bounds(spec));
  const double E_limited = diffusion.capacity_integral(theta);
  r.budget.capacity = (E_star - I_star) - (E_old - I_old) + (E_limited - E_solved);
  return r;
}

EnergyBudget solve_steady_energy(concentration::DgAdvection& op, const concentration::InflowFlux& inflow,
                                 EnergyOperator& diffusion, const Materials& mat, const WallCondition& wall,
                                 const ThermalSpec& spec, std::span<const double> dissipation_q,
                                 std::span<double> theta) {
  const auto& g = diffusion.grid();
  const int n = diffusion.n_dofs(), nx = g.nx(), ny = g.ny();
  diffusion.assemble(mat, wall, spec.peclet, std::numeric_limits<double>::infinity());
  // L(f) = B f + g0 by probing: colour (i mod cx, j mod 3) touches each element's closed
  // neighbourhood (itself and its 4 edge neighbours) at most once
  std::vector<double> zero(n, 0.0), g0(n), f(n), L(n);
  op.rhs(zero, inflow, g0);
  const int cx = (!g.periodic_x() || nx % 3 == 0) ? std::min(3, nx) : nx, cy = std::min(3, ny);
  std::vector<Eigen::Triplet<double>> tB;
  for (int ci = 0; ci < cx; ++ci)
    for (int cj = 0; cj < cy; ++cj)
      for (int k = 0; k < 4; ++k) {
        std::fill(f.begin(), f.end(), 0.0);
        for (int j = cj; j < ny; j += cy)
          for (int i = ci; i < nx; i += cx) f[4 * g.element(i, j) + k] = 1;
        op.rhs(f, inflow, L);
        for (int j = cj; j < ny; j += cy)
          for (int i = ci; i < nx; i += cx) {
            const int e = g.element(i, j);
            int nb[5] = {e, -1, -1, -1, -1};
            if (i > 0 || g.periodic_x()) nb[1] = g.element((i + nx - 1) % nx, j);
            if (i < nx - 1 || g.periodic_x()) nb[2] = g.element((i + 1) % nx, j);
            if (j > 0) nb[3] = g.element(i, j - 1);
            if (j < ny - 1) nb[4] = g.element(i, j + 1);
            for (int a = 0; a < 5; ++a) {
              if (nb[a] < 0 || (a > 0 && nb[a] == e)) continue;
              bool seen = false;
              for (int b2 = 1; b2 < a; ++b2) seen |= nb[b2] == nb[a];
              if (seen) continue;
              for (int k2 = 0; k2 < 4; ++k2) {
                const double v = L[4 * nb[a] + k2] - g0[4 * nb[a] + k2];
                if (v != 0) tB.emplace_back(4 * nb[a] + k2, 4 * e + k, v);
              }
            }
          }
      }
  Eigen::SparseMatrix<double> B(n, n), Mc(n, n);
  B.setFromTriplets(tB.begin(), tB.end());
  std::vector<Eigen::Triplet<double>> tM;
  const auto& Me = diffusion.capacity_mass();
  for (int e = 0; e < g.n_elements(); ++e)
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l) tM.emplace_back(4 * e + k, 4 * e + l, Me[e][4 * k + l]);
  Mc.setFromTriplets(tM.begin(), tM.end());
  Eigen::SparseMatrix<double> A = diffusion.matrix() - Mc * B;
  A.makeCompressed();
  Eigen::Map<const Eigen::VectorXd> g0v(g0.data(), n), gd(diffusion.dirichlet_rhs().data(), n);
  Eigen::VectorXd rhs = Mc * g0v + gd, src = Eigen::VectorXd::Zero(n);
  EnergyBudget budget;
  if (spec.brinkman > 0 && !dissipation_q.empty()) {
    const auto s = heating_density(mat, dissipation_q);
    diffusion.add_source(s, spec.brinkman / spec.peclet, std::span<double>(src.data(), n));
    rhs += src;
    budget.heating = src.sum();
  }
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw std::runtime_error("energy: the steady energy system is singular");
  const Eigen::VectorXd x = lu.solve(rhs);
  std::copy(x.data(), x.data() + n, theta.begin());
  // the steady budget (rates): advected = ∫ L(θ) with the c*-weight, diffused = the boundary inflow
  op.rhs(theta, inflow, L);
  Eigen::Map<const Eigen::VectorXd> Lv(L.data(), n);
  budget.advected = (Mc * Lv).sum();
  const auto in = diffusion.boundary_inflow(theta);
  for (int s = 0; s < 4; ++s) budget.diffused_side[s] = in[s], budget.diffused += in[s];
  return budget;
}

}  // namespace moldfill::thermal
