// The frozen layer's factor on the melt's viscosity (thermal::NoFlow, docs/method.md §7): log η
// blended linearly over θ_nf ± 0.02, continuous and monotone, on the melt only (air never frozen).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/analysis.h"
#include "mesh/Grid.h"
#include "rheology/Viscosity.h"
#include "stokes/QuadratureViscosity.h"
#include "thermal/ThermalSpec.h"

namespace moldfill {
namespace {

thermal::NoFlow frozen(double theta_nf, double ratio) {
  return {.enabled = true, .temperature = theta_nf, .viscosity_ratio = ratio};
}

TEST(NoFlowFactor, BlendValuesAtTheBandEdgesAndCentre) {
  const auto f = frozen(0.3, 1e4);
  // the band's edges θ_nf ± 0.02 (to round-off in θ_nf ± 0.02 itself), and its centre
  EXPECT_NEAR(f(0.28), 1e4, 1e-9 * 1e4);
  EXPECT_NEAR(f(0.30), 1e2, 1e-10);  // log-linear: the geometric mean at θ_nf
  EXPECT_NEAR(f(0.32), 1.0, 1e-12);
  EXPECT_EQ(f(0.2799), 1e4);
  EXPECT_EQ(f(0.3201), 1.0);
  EXPECT_NEAR(f(0.29), 1e3, 1e-9);
  EXPECT_NEAR(f(0.31), 1e1, 1e-11);
  EXPECT_DOUBLE_EQ(f(0.0), 1e4);
  EXPECT_DOUBLE_EQ(f(1.0), 1.0);
  EXPECT_DOUBLE_EQ(f(1.5), 1.0);  // viscous heating may lift θ above 1
  const thermal::NoFlow off{};
  for (double th : {0.0, 0.28, 0.3, 1.0}) EXPECT_EQ(off(th), 1.0);
}

TEST(NoFlowFactor, ContinuousAndMonotone) {
  const auto f = frozen(0.3, 1e4);
  // log f is piecewise linear with slope log(1e4)/0.04 ≈ 230 in the band: over a step of 1e-6 it
  // changes by at most 2.3e-4 (relative), anywhere, and never increases with θ
  const double step = 1e-6, slope = std::log(1e4) / 0.04;
  double prev = f(0.2);
  for (double th = 0.2 + step; th <= 0.4; th += step) {
    const double v = f(th);
    EXPECT_LE(v, prev) << th;
    EXPECT_LE(std::abs(std::log(v / prev)), slope * step * (1 + 1e-6)) << th;
    prev = v;
  }
}

// η* at the quadrature points: φ = 0 (air) is never frozen, φ = 1 is ratio × a_T η_f(a_T γ̇),
// a mixture blends the frozen melt with air.
TEST(NoFlowFactor, ActsOnTheMeltOnlyBeforeTheAirBlend) {
  const mesh::Grid g(4, 3, 4, 1);
  const std::size_t n = 4 * g.n_elements();
  const std::vector<double> cold(n, 0.1), hot(n, 1.0);
  for (double ph : {0.0, 0.5, 1.0}) {
    const std::vector<double> phi(n, ph);
    stokes::FlowProblem p{.fluid = rheology::Newtonian{2.0}, .air_viscosity = 1e-3, .phi = phi};
    p.no_flow = frozen(0.3, 1e4);
    p.shift = {.exponential = true, .b = 3};
    p.theta = cold;
    const double melt = 1e4 * 2.0 * std::exp(-3 * (0.1 - 1));
    for (double v : stokes::quadrature_viscosity(g, p, {}))
      EXPECT_NEAR(v, rheology::mixture_viscosity(melt, 1e-3, ph), 1e-12 * melt) << "phi " << ph;
    p.theta = hot;
    for (double v : stokes::quadrature_viscosity(g, p, {}))
      EXPECT_DOUBLE_EQ(v, rheology::mixture_viscosity(2.0, 1e-3, ph)) << "phi " << ph;
  }
  // a shear-thinning melt: the factor multiplies a_T η_f(a_T γ̇) (γ̇ = 0 without a flow)
  const std::vector<double> phi(n, 1.0);
  const rheology::CarreauYasuda cy{.eta0 = 1, .eta_inf = 0, .lambda = 1, .n = 0.5, .a = 2};
  stokes::FlowProblem p{.fluid = cy, .phi = phi};
  p.no_flow = frozen(0.5, 100);
  p.theta = cold;
  for (double v : stokes::quadrature_viscosity(g, p, {})) EXPECT_NEAR(v, 100 * cy(0.0), 1e-12);
}

// analyze against the skin (analysis.h): δ linear between 0 at d, the stations and 0 at the wetted
// front; a particle 0.085 from the wall is not near it (D = 0.05) but 0.045 from a skin of 0.04.
TEST(SkinAnalysis, ThicknessBetweenStationsAndArrivalsAgainstTheSkin) {
  rundata::RunData d;
  d.info.filling = true, d.info.buffer_length = 1, d.info.length = 10, d.info.height = 1;
  d.info.particle_radius = 0.025, d.info.no_flow_temperature = 0.3;
  const double nan = std::nan("");
  d.frozen = {{0, 2, nan, nan, nan, 0, 0},
              {0, 3, nan, nan, nan, 0, 0},
              {1, 2, 0.02, 0.01, 0.9, 1, 1},
              {1, 3, 0.04, 0.03, 0.8, 1, 1}};
  d.front = {{0, 1, 1, 1}, {1, 2, 4.2, 4}};
  EXPECT_DOUBLE_EQ(analysis::skin_thickness(d, 1, 0.5, true), 0);
  EXPECT_NEAR(analysis::skin_thickness(d, 1, 1.5, true), 0.01, 1e-15);
  EXPECT_NEAR(analysis::skin_thickness(d, 1, 2.5, true), 0.03, 1e-15);
  EXPECT_NEAR(analysis::skin_thickness(d, 1, 2.5, false), 0.02, 1e-15);
  EXPECT_NEAR(analysis::skin_thickness(d, 1, 3.5, true), 0.02, 1e-15);
  EXPECT_DOUBLE_EQ(analysis::skin_thickness(d, 1, 4.5, true), 0);
  EXPECT_DOUBLE_EQ(analysis::skin_thickness(d, 0, 2.5, true), 0);  // no skin before the melt came
  d.particles = {{0, 7, 1, 0.5, 0.5}, {1, 7, 1, 3, 0.085}};
  const auto f = analysis::thermal_findings(d, 1);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->n_arrivals_wall, 0);
  EXPECT_EQ(f->n_arrivals_skin, 1);
  EXPECT_EQ(f->wall_order_skin.n_bottom, 1);
  EXPECT_DOUBLE_EQ(f->max_thickness, 0.04);
  ASSERT_EQ(f->stations.size(), 2u);
  EXPECT_EQ(f->stations[1].t.size(), 2u);
  rundata::RunData isothermal = d;
  isothermal.frozen.clear();
  EXPECT_FALSE(analysis::thermal_findings(isothermal, 1).has_value());
}

}  // namespace
}  // namespace moldfill
