// The frozen layer and the wall heat at a station x of the mold (docs/method.md §7, frozen.csv):
//
//   frozen_bottom, frozen_top  distance from each wall to the first θ = θ_nf crossing along the vertical
//                              line x (θ Q1disc: linear along the line inside an element; a jump across
//                              an element edge that passes θ_nf is a crossing at the edge); 0 at a dry
//                              wall (φ < 0.5 there) and without no_flow; the height H where θ < θ_nf on
//                              the whole line
//   bulk_temperature           ∫ φ u θ dy / ∫ φ u dy (3 Gauss points per element)
//   wall_heat_flux_*           the heat flowing from the melt into the wall, in units of k ΔT / H
//                              (positive when the mold takes heat): the SIPG boundary flux of the
//                              discrete θ, −k* ∂θ/∂n + σ (θ − θ_D) with σ = 10 k*/h at a wall held at θ_D,
//                              Bi θ at a Robin wall, 0 where the wall is insulated
// A station the melt covers less than half of (∫ φ dy < H/2) has no frozen thickness and no bulk
// temperature yet: those three columns are NaN. On an element edge the line takes the mean of the
// two columns' traces.
#pragma once

#include <span>
#include <vector>

#include "mesh/Grid.h"
#include "thermal/EnergyOperator.h"
#include "thermal/Materials.h"
#include "thermal/ThermalSpec.h"

namespace moldfill::thermal {

/// One row of frozen.csv (without t).
struct StationRow {
  double x = 0;
  double frozen_bottom = 0, frozen_top = 0;
  double bulk_temperature = 0;
  double wall_heat_flux_bottom = 0, wall_heat_flux_top = 0;
};

/// The stations of frozen.csv: spec.stations, or every unit of length past the buffer zone
/// (x = d + 1, d + 2, … < length; d = 0 without filling).
std::vector<double> station_positions(const ThermalSpec& spec, double buffer_length, double length);

/// The row of the station x. velocity: Q2 nodal (u, v) pairs; phi: Q1disc (empty: all melt);
/// wall: the diffusive condition of the walls now; mat: c*, k* now.
StationRow measure_station(const mesh::Grid& grid, const Materials& mat, const WallCondition& wall,
                           std::span<const double> theta, std::span<const double> phi,
                           std::span<const double> velocity, const NoFlow& no_flow, double x);

}  // namespace moldfill::thermal
