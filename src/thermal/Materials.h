// The capacity and conductivity ratios c*, k* of the energy equation at a point (docs/method.md §7):
// 1 in the melt, the air's blended by φ̂ = clip(φ, 0, 1) as the viscosity is, the particles' inside
// the rings' disks:
//
//   c* = χ c_p + (1 − χ) (φ̂ + (1 − φ̂) c_air),   k* likewise,   χ = 1 inside a disk, else 0.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "mesh/Grid.h"
#include "particles/ParticleSet.h"
#include "thermal/ThermalSpec.h"

namespace moldfill::thermal {

class Materials {
 public:
  /// All melt (c* = k* = 1), no disks.
  explicit Materials(const mesh::Grid& grid);
  /// @param phi        Q1disc φ (4 per element; a view, kept alive by the caller); empty: all melt
  /// @param particles  the disks (their centres and radii now); may be null
  Materials(const mesh::Grid& grid, const ThermalSpec& spec, std::span<const double> phi,
            const particles::ParticleSet* particles);

  /// Whether the point (x, y) of element e lies inside a particle's disk.
  bool in_disk(int e, double x, double y) const;
  /// φ̂ at the reference point (xi, eta) of element e.
  double melt_fraction(int e, double xi, double eta) const;
  /// c* and k* at the reference point (xi, eta) of element e.
  std::array<double, 2> capacity_conductivity(int e, double xi, double eta) const;
  const mesh::Grid& grid() const { return grid_; }

 private:
  const mesh::Grid& grid_;
  std::span<const double> phi_;
  double k_air_ = 1, c_air_ = 1, k_p_ = 1, c_p_ = 1;
  std::vector<std::array<double, 3>> disks_;  // x, y, R
  std::vector<int> first_, list_;             // per element: disks_ indices list_[first_[e] .. first_[e+1])
};

}  // namespace moldfill::thermal
