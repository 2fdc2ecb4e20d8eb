// The case's thermal section (docs/method.md §7): the dimensionless numbers of the energy equation,
// the material ratios of air and particles, the wall conditions and the temperature shift of the
// melt's viscosity. θ = (T − T_w)/(T_m − T_w): the melt enters at θ = 1, the mold is at θ = 0.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "rheology/Viscosity.h"

namespace moldfill::thermal {

/// The thermal condition of one boundary segment of a case without filling (default insulated).
enum class ThermalBcType { insulated, temperature, outflow };
struct ThermalBc {
  ThermalBcType type = ThermalBcType::insulated;
  double value = 0;  ///< θ on the segment (type temperature)
};

/// filling's dry mold walls: insulated, or as the wetted walls.
enum class DryWallsThermal { insulated, walls };

/// a_T = exp(−b (θ − 1)) (time–temperature superposition, exponential), or 1 (none).
struct Shift {
  bool exponential = false;
  double b = 0;
  double operator()(double theta) const { return exponential ? std::exp(-b * (theta - 1)) : 1.0; }
};

/// The frozen layer (docs/method.md §7): below θ_nf = `temperature` the melt's η is multiplied by
/// `viscosity_ratio`. log η is blended linearly in θ over θ_nf ± half_width (half_width = 0.02), so
/// that the factor is continuous and monotone: ratio for θ ≤ θ_nf − 0.02, √ratio at θ_nf, 1 for
/// θ ≥ θ_nf + 0.02. It multiplies the melt's a_T η_f(a_T γ̇) only, before the blend with air (cold
/// air is never frozen).
struct NoFlow {
  static constexpr double half_width = 0.02;
  bool enabled = false;
  double temperature = 0.3;      ///< θ_nf
  double viscosity_ratio = 1e4;  ///< η(frozen) / η(melt)
  double operator()(double theta) const {
    if (!enabled || theta >= temperature + half_width) return 1.0;
    if (theta <= temperature - half_width) return viscosity_ratio;
    const double s = (temperature + half_width - theta) / (2 * half_width);  // 0 .. 1 across the band
    return std::exp(s * std::log(viscosity_ratio));
  }
};

struct ThermalSpec {
  double peclet = 1;                                      ///< Pe = ρ c U H / k of the melt
  double brinkman = 0;                                    ///< Br = η0 U² / (k ΔT); 0: no viscous heating
  double biot = std::numeric_limits<double>::infinity();  ///< wetted mold walls; inf: θ = 0 there
  DryWallsThermal dry_walls = DryWallsThermal::insulated;
  double air_conductivity = 0.1, air_capacity = 1e-3, air_initial = 0;  ///< ratios to the melt's
  double particle_conductivity = 1, particle_capacity = 1;              ///< ratios to the melt's
  Shift shift;
  NoFlow no_flow;  ///< absent (enabled false): no frozen layer
  /// x of the frozen.csv stations; empty: the default (every unit of length past the buffer zone,
  /// thermal::station_positions)
  std::vector<double> stations;
};

/// The melt's viscosity at shear rate γ̇ and temperature θ: the frozen layer's factor times
/// a_T η_f(a_T γ̇) (docs/method.md §7), before the blend with air; without a thermal section (spec
/// null) η_f(γ̇). The quadrature viscosity of the flow (stokes) applies the same factors in its loop.
inline double melt_viscosity(const rheology::FluidModel& m, double shear_rate, double theta,
                             const ThermalSpec* spec) {
  if (!spec) return rheology::melt_viscosity(m, shear_rate, 1.0);
  return rheology::melt_viscosity(m, shear_rate, spec->shift(theta)) * spec->no_flow(theta);
}

}  // namespace moldfill::thermal
