// Seeded, non-overlapping particle placement: the random initial particles of a case and the
// injection of sets into the buffer zone (docs/method.md). Random sequential addition with a bounded
// number of attempts; a count that cannot be placed is an error saying what to change. Every gap is
// the geometry's (particles/geometry.h), wrapped across x = 0 ≡ L when the grid is periodic.
#pragma once

#include <array>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "mesh/Grid.h"
#include "particles/ParticleSet.h"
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

/// What the particles added by a placement are: shape, collocation points, set number.
struct NewParticles {
  Circle shape;
  int n_points = 0;
  int set = 0;
};

/// particles.random: `count` particles drawn from a generator seeded with `seed`, centres in
/// x ∈ region_x (narrowed to keep min_gap from the side walls unless the grid is periodic) and
/// min_gap clear of the walls y = 0, H, at least min_gap apart and from every particle already in P
/// (the listed ones); appended to P with ids from next_id (advanced). Throws std::invalid_argument
/// when they cannot be placed or one overlaps a particle of P (naming it).
void add_random_particles(ParticleSet& P, const mesh::Grid& grid, const NewParticles& add, int count,
                          std::array<double, 2> region_x, double min_gap, unsigned seed, int& next_id);

/// One injected set at the pattern's centres, appended to P with ids from next_id (advanced): a
/// centre closer than min_gap to a particle already in P is skipped, or with refuse_overlap stops with
/// std::runtime_error naming the set, the time t and the particle. Returns the number skipped.
int add_injected_set(ParticleSet& P, const mesh::Grid& grid, const NewParticles& add,
                     std::span<const std::array<double, 2>> pattern, double min_gap, bool refuse_overlap,
                     double t, int& next_id);

}  // namespace moldfill::particles
