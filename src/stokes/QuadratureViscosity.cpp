#include "stokes/QuadratureViscosity.h"

#include <array>
#include <thread>

#include "fe/Elements.h"
#include "linalg/DirectSolver.h"

namespace moldfill::stokes {

std::vector<double> quadrature_viscosity(const mesh::Grid& grid, const FlowProblem& problem,
                                         const FlowSolution& flow) {
  const rheology::FluidModel& fluid = problem.fluid;
  const double eta_air = problem.air_viscosity;
  const std::span<const double> phi = problem.phi;
  const auto quad = fe::gauss_square(n_quad_1d);
  const int n_el = grid.n_elements();
  std::vector<double> eta(static_cast<std::size_t>(n_quad) * n_el);
  const bool newtonian = rheology::is_newtonian(fluid);
  const bool have_u = !flow.velocity.empty();
  std::array<std::array<double, 4>, n_quad> Q1v{};
  for (int q = 0; q < n_quad; ++q) Q1v[q] = fe::Q1::values(quad.xi[q], quad.eta[q]);
  const double eta_const = newtonian ? rheology::fluid_viscosity(fluid, 0.0) : 0.0;
  // the temperature shift of the melt (docs/method.md §7): a_T(θ) at the point, θ Q1disc
  // and the frozen layer's factor on it (docs/method.md §7, thermal::NoFlow)
  const bool shifted = !problem.theta.empty() && problem.shift.exponential;
  const bool frozen = !problem.theta.empty() && problem.no_flow.enabled;
  auto theta_at = [&](int e, int q) {
    double th = 0;
    for (int k = 0; k < 4; ++k) th += Q1v[q][k] * problem.theta[4 * e + k];
    return th;
  };
  // the shape-function gradients at the quadrature points, scaled as evaluate() does (same
  // arithmetic, so the same γ̇ to the bit, without evaluate()'s shape functions per point)
  // (per row kind: graded rows differ in jy)
  using Table = std::array<std::array<double, 9>, n_quad>;
  std::vector<Table> GXr(grid.n_row_kinds()), GYr(grid.n_row_kinds());
  for (int j = 0; j < grid.ny(); ++j) {
    const double jx = 2 / grid.hx(), jy = 2 / grid.hy(j);
    Table &GX = GXr[grid.row_kind(j)], &GY = GYr[grid.row_kind(j)];
    for (int q = 0; q < n_quad; ++q) {
      std::array<double, 9> gx{}, gy{};
      fe::Q2::gradients(quad.xi[q], quad.eta[q], gx, gy);
      for (int a = 0; a < 9; ++a) GX[q][a] = jx * gx[a], GY[q][a] = jy * gy[a];
    }
  }
  auto elements = [&](int e0, int e1) {
    for (int e = e0; e < e1; ++e) {
      const int kind = grid.row_kind(grid.element_j(e));
      const Table &GX = GXr[kind], &GY = GYr[kind];
      std::array<double, 9> ua{}, va{};
      if (!newtonian && have_u) {
        const auto nodes = grid.element_q2_nodes(e);
        for (int a = 0; a < 9; ++a)
          ua[a] = flow.velocity[2 * nodes[a]], va[a] = flow.velocity[2 * nodes[a] + 1];
      }
      for (int q = 0; q < n_quad; ++q) {
        const double th = shifted || frozen ? theta_at(e, q) : 0.0;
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
          ef = shifted ? rheology::melt_viscosity(fluid, r.shear_rate(), problem.shift(th))
                       : rheology::fluid_viscosity(fluid, r.shear_rate());
        } else if (shifted) {
          ef = problem.shift(th) * eta_const;
        }
        if (frozen) ef *= problem.no_flow(th);
        double ph = 1;
        if (!phi.empty()) {
          ph = 0;
          for (int k = 0; k < 4; ++k) ph += Q1v[q][k] * phi[4 * e + k];
        }
        eta[n_quad * e + q] = rheology::mixture_viscosity(ef, eta_air, ph);
      }
    }
  };
  if (linalg::thread_count() >= 2 && (!newtonian || shifted || frozen) &&
      n_el >= 1000) {  // independent elements
    std::thread first([&] { elements(0, n_el / 2); });
    elements(n_el / 2, n_el);
    first.join();
  } else {
    elements(0, n_el);
  }
  return eta;
}

std::vector<double> quadrature_dissipation(const mesh::Grid& grid, const FlowProblem& problem,
                                           const FlowSolution& flow) {
  std::vector<double> d = quadrature_viscosity(grid, problem, flow);
  if (flow.velocity.empty()) return std::vector<double>(d.size(), 0.0);
  const auto quad = fe::gauss_square(n_quad_1d);
  for (int j = 0; j < grid.ny(); ++j) {
    const double jx = 2 / grid.hx(), jy = 2 / grid.hy(j);
    std::array<std::array<double, 9>, n_quad> GX{}, GY{};
    for (int q = 0; q < n_quad; ++q) {
      std::array<double, 9> gx{}, gy{};
      fe::Q2::gradients(quad.xi[q], quad.eta[q], gx, gy);
      for (int a = 0; a < 9; ++a) GX[q][a] = jx * gx[a], GY[q][a] = jy * gy[a];
    }
    for (int i = 0; i < grid.nx(); ++i) {
      const int e = grid.element(i, j);
      const auto nodes = grid.element_q2_nodes(e);
      for (int q = 0; q < n_quad; ++q) {
        PointValue r;
        for (int a = 0; a < 9; ++a) {
          const double u = flow.velocity[2 * nodes[a]], v = flow.velocity[2 * nodes[a] + 1];
          r.dudx += GX[q][a] * u, r.dudy += GY[q][a] * u, r.dvdx += GX[q][a] * v, r.dvdy += GY[q][a] * v;
        }
        const double g = r.shear_rate();
        d[n_quad * e + q] *= g * g;
      }
    }
  }
  return d;
}

}  // namespace moldfill::stokes
