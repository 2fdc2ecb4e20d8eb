#include <gtest/gtest.h>

#include <cmath>

#include "rheology/Viscosity.h"

using namespace moldfill::rheology;

TEST(Rheology, CarreauYasudaFormulaAndLimits) {
  const CarreauYasuda cy{1.0, 0.2, 1.6, 0.2, 1.25};
  EXPECT_NEAR(cy(0.0), 1.0, 1e-15);
  EXPECT_NEAR(cy(1e9), 0.2, 1e-3);
  const double g = 0.7;
  EXPECT_NEAR(cy(g), 0.2 + 0.8 * std::pow(1 + std::pow(1.6 * g, 1.25), (0.2 - 1) / 1.25), 1e-15);
  const double h = 1e-6;
  EXPECT_NEAR(cy.derivative(g), (cy(g + h) - cy(g - h)) / (2 * h), 1e-8);
  EXPECT_LT(cy(2.0), cy(1.0));  // shear-thinning
}

TEST(Rheology, CrossFormulaAndLimits) {
  const Cross c{2.0, 0.1, 0.5, 0.3};
  EXPECT_NEAR(c(0.0), 2.0, 1e-15);
  EXPECT_NEAR(c(3.0), 0.1 + 1.9 / (1 + std::pow(1.5, 0.7)), 1e-15);
  EXPECT_NEAR(c(1e12), 0.1, 1e-6);
  const double h = 1e-6;
  EXPECT_NEAR(c.derivative(3.0), (c(3.0 + h) - c(3.0 - h)) / (2 * h), 1e-8);
}

TEST(Rheology, PowerLawWithCutoff) {
  const PowerLaw p{3.0, 0.5, 0.01};
  EXPECT_NEAR(p(4.0), 3.0 * std::pow(4.0, -0.5), 1e-15);
  EXPECT_NEAR(p(0.0), 3.0 * std::pow(0.01, -0.5), 1e-12);  // finite below the cut-off
  EXPECT_NEAR(p(0.001), p(0.01), 1e-15);
}

TEST(Rheology, NewtonianAndMixture) {
  const FluidModel m = Newtonian{2.5};
  EXPECT_TRUE(is_newtonian(m));
  EXPECT_EQ(fluid_viscosity(m, 123.0), 2.5);
  EXPECT_NEAR(mixture_viscosity(2.0, 1e-3, 1.0), 2.0, 1e-15);
  EXPECT_NEAR(mixture_viscosity(2.0, 1e-3, 0.0), 1e-3, 1e-15);
  EXPECT_NEAR(mixture_viscosity(2.0, 1e-3, 0.25), 0.25 * 2.0 + 0.75e-3, 1e-15);
  // φ outside [0, 1] (DG over/undershoot) is clipped for the viscosity only
  EXPECT_NEAR(mixture_viscosity(2.0, 1e-3, 1.1), 2.0, 1e-15);
  EXPECT_NEAR(mixture_viscosity(2.0, 1e-3, -0.05), 1e-3, 1e-15);
}
