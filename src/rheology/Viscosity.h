// Viscosity laws η_f(γ̇) of generalized Newtonian fluids and the fluid/air blend of the
// pseudo-concentration method (docs/method.md §1):  η* = φ̂ η_f(γ̇) + (1 − φ̂) η_air,  φ̂ = clip(φ, 0, 1).
#pragma once

#include <algorithm>
#include <cmath>
#include <string_view>
#include <variant>

namespace moldfill::rheology {

/// η = η0.
struct Newtonian {
  /// The model's name in the case file (fluid.model), the outputs and the figures.
  static constexpr std::string_view name() { return "newtonian"; }
  double viscosity = 1;
  double operator()(double) const { return viscosity; }
  /// dη/dγ̇
  double derivative(double) const { return 0; }
};

/// Carreau–Yasuda: (η − η∞)/(η0 − η∞) = [1 + (λγ̇)^a]^((n−1)/a).
struct CarreauYasuda {
  /// The model's name in the case file (fluid.model), the outputs and the figures.
  static constexpr std::string_view name() { return "carreau-yasuda"; }
  double eta0 = 1, eta_inf = 0, lambda = 1, n = 1, a = 2;
  double operator()(double g) const {
    return eta_inf + (eta0 - eta_inf) * std::pow(1 + std::pow(lambda * g, a), (n - 1) / a);
  }
  double derivative(double g) const {
    if (g <= 0) return 0;  // the one-sided limit for a > 1; γ̇ = 0 exactly is a plug anyway
    const double la = std::pow(lambda * g, a);
    return (eta0 - eta_inf) * (n - 1) * std::pow(1 + la, (n - 1) / a - 1) * la / g;
  }
};

/// Cross: (η − η∞)/(η0 − η∞) = 1/[1 + (λγ̇)^(1−n)].
struct Cross {
  /// The model's name in the case file (fluid.model), the outputs and the figures.
  static constexpr std::string_view name() { return "cross"; }
  double eta0 = 1, eta_inf = 0, lambda = 1, n = 1;
  double operator()(double g) const { return eta_inf + (eta0 - eta_inf) / (1 + std::pow(lambda * g, 1 - n)); }
  double derivative(double g) const {
    if (g <= 0) return 0;
    const double m = 1 - n, lm = std::pow(lambda * g, m);
    return -(eta0 - eta_inf) * m * lm / (g * (1 + lm) * (1 + lm));
  }
};

/// Power law with a lower cut-off: η = k · max(γ̇, γ̇_min)^(n−1).
struct PowerLaw {
  /// The model's name in the case file (fluid.model), the outputs and the figures.
  static constexpr std::string_view name() { return "power-law"; }
  double k = 1, n = 1, shear_rate_min = 1e-3;
  double operator()(double g) const { return k * std::pow(std::max(g, shear_rate_min), n - 1); }
  double derivative(double g) const { return g < shear_rate_min ? 0.0 : k * (n - 1) * std::pow(g, n - 2); }
};

using FluidModel = std::variant<Newtonian, CarreauYasuda, Cross, PowerLaw>;

inline double fluid_viscosity(const FluidModel& m, double shear_rate) {
  return std::visit([&](const auto& law) { return law(shear_rate); }, m);
}
/// The name() of the law m holds.
inline std::string_view model_name(const FluidModel& m) {
  return std::visit([](const auto& law) { return law.name(); }, m);
}
inline bool is_newtonian(const FluidModel& m) { return std::holds_alternative<Newtonian>(m); }

/// The melt's viscosity at temperature shift a_T (time–temperature superposition):
/// η = a_T η_f(a_T γ̇); a_T = 1 gives η_f(γ̇) to the bit.
inline double melt_viscosity(const FluidModel& m, double shear_rate, double a_T) {
  if (a_T == 1) return fluid_viscosity(m, shear_rate);
  return a_T * fluid_viscosity(m, a_T * shear_rate);
}

/// Mixture viscosity η* = φ̂ η_f + (1 − φ̂) η_air with φ̂ = φ clipped to [0, 1] (viscosity only).
inline double mixture_viscosity(double eta_fluid, double eta_air, double phi) {
  const double ph = std::clamp(phi, 0.0, 1.0);
  return ph * eta_fluid + (1 - ph) * eta_air;
}

}  // namespace moldfill::rheology
