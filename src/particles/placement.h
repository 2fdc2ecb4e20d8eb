// Seeded, non-overlapping particle placement: the random initial particles of a case and the
// injection pattern of the buffer zone (SPEC §2). Random sequential addition with a bounded
// number of attempts; a count that cannot be placed is an error saying what to change.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "particles/geometry.h"

namespace moldfill::particles {

/// A box of allowed centres x ∈ [x[0], x[1]], y ∈ [y[0], y[1]].
struct Region {
  std::array<double, 2> x, y;
};

/// Centres of `count` particles of this shape in the region, drawn from gen, each pair at least
/// min_gap apart (closer_than, with x wrapped for a period > 0 so that pairs across the seam count).
/// Throws std::invalid_argument (naming `what`) when count centres cannot be placed.
std::vector<std::array<double, 2>> place_random(int count, const Region& region, const Circle& shape,
                                                double min_gap, double period, std::mt19937_64& gen,
                                                const std::string& what);

/// The region allowed for injected centres of this shape in a buffer zone [0, d] × [0, h]
/// (docs/method.md): at least R + gap from the walls and x = 0, and at least 2R + gap upstream of x = d.
Region injection_region(double d, double h, const Circle& shape, double gap);

}  // namespace moldfill::particles
