// The frozen layer (docs/method.md §7) on a filled channel at steady state: a melt at θ = 1 enters a
// channel of height H = 1 at mean velocity U = 1 and meets walls at θ = 0 from x0 = 1.5 on (before x0
// the walls are insulated, so the Stokes flow has become Poiseuille, u = 6 y (1 − y), by then).
//
// The conduction estimate near the gate (x − x0 ≪ Pe H, the thermal layer thin against H): the skin
// 0 < y < δ(x) is at rest (its viscosity 10⁴ times the melt's) and the melt next to it moves in simple
// shear along its edge at the wall rate γ̇ = 6 U / H (the Lévêque limit): u = γ̇ (y − δ),
// v = γ̇ δ' (y − δ) (continuity; the edge is a streamline). The energy equation
// u ∂θ/∂x + v ∂θ/∂y = (1/Pe) ∂²θ/∂y² (axial conduction neglected) has, with a = (9 (x − x0) / (γ̇ Pe))^{1/3},
// η = y / a and δ = η_δ a, the similarity solution θ = f(η):
//   skin (u = v = 0):  f'' = 0                      → f = C η
//   melt:              f'' = −3 (η − η_δ)² f'       → f' = C exp(−(η − η_δ)³)   (Lévêque from the edge)
// f, f' continuous at η_δ (one conductivity), f(0) = 0 (the wall), f(η_δ) = θ_nf, f(∞) = 1:
//   C η_δ = θ_nf,  C (η_δ + Γ(4/3)) = 1   →   η_δ = Γ(4/3) θ_nf / (1 − θ_nf) = 0.3827 for θ_nf = 0.3
// (the heat the melt's Lévêque layer gives up, (1 − θ_nf)/(Γ(4/3) a), crosses the skin by conduction,
// θ_nf/δ). Without the frozen layer the θ = 0.3 isotherm is Lévêque's own η = 0.2692, 30 % closer to the
// wall. Tolerance 6 % at x − x0 = 0.25 … 1 (Pe = 1000, δ = 0.028 … 0.044, 7 … 10 wall rows of 0.004):
// the estimate's neglects — the skin narrows the channel (the edge's shear rate 6 U/(H − 2δ)², δ
// thinner by ~γ̇^{-1/3}: −2 … −3 %), the profile's curvature slows the melt in the thermal layer
// (thicker), the blend over θ_nf ± 0.02 puts the edge of the melt at rest at θ_e = 0.316 rather than
// θ_nf (δ thicker by 2.3 %), the wall's temperature jump at x0 and axial conduction (x Pe = 250 …
// 1000) — and the discretization (the same mesh matches Lévêque's isotherm without the skin within
// 2.2 … 3.7 % at the first three stations). Measured: within 2.5 %. The run without the viscosity
// jump (ratio 1) is 25 … 30 % below the estimate: the second test shows that it fails there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/case_file.h"
#include "sim/Simulation.h"
#include "stokes/Solution.h"

namespace moldfill {
namespace {

constexpr double kPeclet = 1000, kThetaNf = 0.3, kX0 = 1.5;

std::string channel(double ratio) {
  return "name: frozen-channel\ndomain: {length: 2.7, height: 1}\nmesh: {nx: 108, ny: 40, wall_cell: 0.004}\n"
         "fluid: {model: newtonian, viscosity: 1}\n"
         "boundaries:\n"
         "  left: {type: velocity, value: [1, 0], thermal: {type: temperature, value: 1}}\n"
         "  right: {type: traction_free, thermal: {type: outflow}}\n"
         "  bottom: [{to: 1.5, type: no_slip}, {from: 1.5, type: no_slip, thermal: {type: temperature, "
         "value: 0}}]\n"
         "  top: [{to: 1.5, type: no_slip}, {from: 1.5, type: no_slip, thermal: {type: temperature, value: "
         "0}}]\n"
         "thermal: {peclet: " +
         std::to_string(kPeclet) + ", no_flow: {temperature: " + std::to_string(kThetaNf) +
         ", viscosity_ratio: " + std::to_string(ratio) +
         "}, stations: [1.75, 2.0, 2.25, 2.5]}\n"
         "time: {dt: 0.01, end: 0}\nsolver: {picard_tol: 1.0e-8, picard_max_iter: 100}\n"
         "output: {fields: false, figures: false}\n";
}

/// η_δ of the similarity solution above.
double eta_delta(double theta_nf) { return std::tgamma(4.0 / 3.0) * theta_nf / (1 - theta_nf); }

/// ∫ u dy over [y0, y1] at x (Simpson, the Q2 velocity is continuous).
double flux(const mesh::Grid& g, const stokes::FlowSolution& f, double x, double y0, double y1) {
  const int n = 400;
  const double h = (y1 - y0) / n;
  double sum = 0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    sum += w * stokes::evaluate(g, f, x, std::clamp(y0 + k * h, 0.0, g.height())).u;
  }
  return sum * h / 3;
}

struct Result {
  std::vector<thermal::StationRow> rows;
  double worst_flux_fraction = 0;
};

Result run(double ratio) {
  sim::Simulation s(io::parse_case(channel(ratio), "test"));
  s.run({});
  Result r;
  r.rows = s.state().stations;
  for (const auto& row : r.rows) {
    const double q = flux(s.grid(), s.state().flow, row.x, 0, 1);
    const double frozen = flux(s.grid(), s.state().flow, row.x, 0, row.frozen_bottom) +
                          flux(s.grid(), s.state().flow, row.x, 1 - row.frozen_top, 1);
    r.worst_flux_fraction = std::max(r.worst_flux_fraction, frozen / q);
  }
  return r;
}

TEST(FrozenLayer, SkinNearTheGateFollowsTheConductionEstimateAndCarriesNoFlow) {
  const double ed = eta_delta(kThetaNf);
  ASSERT_NEAR(ed, 0.3827, 1e-4);
  const Result frozen = run(1e4);
  ASSERT_EQ(frozen.rows.size(), 4u);
  for (const auto& row : frozen.rows) {
    const double estimate = ed * std::cbrt(9 * (row.x - kX0) / (6 * kPeclet));
    std::printf("x = %.2f: frozen %.5f / %.5f, estimate %.5f (%+.1f %%), bulk θ %.4f, wall flux %.3f\n",
                row.x, row.frozen_bottom, row.frozen_top, estimate, 100 * (row.frozen_bottom / estimate - 1),
                row.bulk_temperature, row.wall_heat_flux_bottom);
    EXPECT_NEAR(row.frozen_bottom / estimate, 1, 0.06) << "x = " << row.x;
    EXPECT_NEAR(row.frozen_top, row.frozen_bottom, 1e-6 * row.frozen_bottom) << "symmetric, x = " << row.x;
    EXPECT_GT(row.wall_heat_flux_bottom, 0) << "the mold takes heat";
    EXPECT_LT(row.bulk_temperature, 1);
  }
  std::printf("largest share of the flow rate in the skin: %.2e\n", frozen.worst_flux_fraction);
  EXPECT_LT(frozen.worst_flux_fraction, 1e-3);
}

// The same channel without a frozen layer (viscosity_ratio 1): the θ = θ_nf isotherm is Lévêque's,
// 30 % closer to the wall than the skin's estimate, and the layer below it flows.
TEST(FrozenLayer, WithoutTheViscosityJumpTheIsothermMissesTheEstimateAndFlows) {
  const double ed = eta_delta(kThetaNf);
  const Result melt = run(1.0);
  for (const auto& row : melt.rows) {
    const double estimate = ed * std::cbrt(9 * (row.x - kX0) / (6 * kPeclet));
    std::printf("ratio 1, x = %.2f: isotherm %.5f, estimate %.5f (%+.1f %%)\n", row.x, row.frozen_bottom,
                estimate, 100 * (row.frozen_bottom / estimate - 1));
    EXPECT_GT(std::abs(row.frozen_bottom / estimate - 1), 0.06) << "x = " << row.x;
  }
  EXPECT_GT(melt.worst_flux_fraction, 1e-3);
}

}  // namespace
}  // namespace moldfill
