// Seeded, non-overlapping particle placement: the random initial particles of a case and the
// injection pattern of the buffer zone (SPEC §2). Random sequential addition with a bounded
// number of attempts; a count that cannot be placed is an error saying what to change.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

namespace moldfill::particles {

/// Centres in [x0, x1] × [y0, y1] with pairwise distance >= min_distance, drawn from gen.
/// Throws std::invalid_argument (naming `what`) when count centres cannot be placed.
std::vector<std::array<double, 2>> place_random(int count, std::array<double, 2> xr, std::array<double, 2> yr,
                                                double min_distance, std::mt19937_64& gen,
                                                const std::string& what);

/// The region allowed for injected centres in a buffer zone [0, d] × [0, h] (SPEC §2): at least
/// R + gap from the walls and x = 0, and at least 2R + gap upstream of x = d.
struct Region {
  std::array<double, 2> x, y;
};
Region injection_region(double d, double h, double radius, double gap);

}  // namespace moldfill::particles
