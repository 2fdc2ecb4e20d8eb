#include "particles/placement.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace moldfill::particles {

std::vector<std::array<double, 2>> place_random(int count, const Region& region, const Circle& shape,
                                                double min_gap, double period, std::mt19937_64& gen,
                                                const std::string& what) {
  const auto &xr = region.x, &yr = region.y;
  if (count > 0 && (xr[1] < xr[0] || yr[1] < yr[0]))
    throw std::invalid_argument(fmt::format(
        "{}: the region left for particle centres is empty (x in [{}, {}], y in [{}, {}]): use a smaller "
        "radius or min_gap",
        what, xr[0], xr[1], yr[0], yr[1]));
  // uniform doubles from the raw 64-bit stream: the same sequence on every standard library
  auto uniform = [&](double a, double b) {
    return a + (b - a) * (static_cast<double>(gen() >> 11) * 0x1.0p-53);
  };
  std::vector<std::array<double, 2>> c;
  const long max_attempts = 2000L * std::max(count, 1) + 100000;
  long attempts = 0;
  while (static_cast<int>(c.size()) < count) {
    if (++attempts > max_attempts)
      throw std::invalid_argument(what + ": could place only " + std::to_string(c.size()) + " of " +
                                  std::to_string(count) +
                                  " non-overlapping particles in the region: use fewer "
                                  "particles, a smaller radius or min_gap, or a larger region");
    const std::array<double, 2> p{uniform(xr[0], xr[1]), uniform(yr[0], yr[1])};
    bool ok = true;
    for (const auto& q : c)
      if (closer_than(shape, shape, separation(q, p, period), min_gap)) {
        ok = false;
        break;
      }
    if (ok) c.push_back(p);
  }
  return c;
}

Region injection_region(double d, double h, const Circle& shape, double gap) {
  const auto e = shape.half_extent();
  return {{e[0] + gap, d - 2 * e[0] - gap}, {e[1] + gap, h - e[1] - gap}};
}

void add_random_particles(ParticleSet& P, const mesh::Grid& grid, const NewParticles& add, int count,
                          std::array<double, 2> region_x, double min_gap, unsigned seed, int& next_id) {
  const double g = min_gap, period = x_period(grid);
  const auto e = add.shape.half_extent();
  std::mt19937_64 gen(seed);
  const double x0 = grid.periodic_x() ? region_x[0] : std::max(region_x[0], e[0] + g);
  const double x1 = grid.periodic_x() ? region_x[1] : std::min(region_x[1], grid.length() - e[0] - g);
  const auto centres = place_random(count, {{x0, x1}, {e[1] + g, grid.height() - e[1] - g}}, add.shape, g,
                                    period, gen, "particles.random");
  const int n_before = P.size();
  for (const auto& xy : centres) {
    for (int i = 0; i < n_before; ++i)
      if (closer_than(P.shape(i), add.shape, separation(P.centre(i), xy, period), g))
        throw std::invalid_argument(
            fmt::format("particles.random: a random particle at ({}, {}) overlaps listed particle {}", xy[0],
                        xy[1], P.id[i]));
    P.add(next_id++, add.set, xy[0], xy[1], add.shape.radius, add.n_points);
  }
}

int add_injected_set(ParticleSet& P, const mesh::Grid& grid, const NewParticles& add,
                     std::span<const std::array<double, 2>> pattern, double min_gap, bool refuse_overlap,
                     double t, int& next_id) {
  const double period = x_period(grid);
  const int n_before = P.size();
  int skipped = 0;
  for (const auto& xy : pattern) {
    int clash = -1;
    for (int i = 0; i < n_before && clash < 0; ++i)
      if (closer_than(P.shape(i), add.shape, separation(P.centre(i), xy, period), min_gap)) clash = i;
    if (clash >= 0) {
      if (refuse_overlap)
        throw std::runtime_error(
            fmt::format("injection of set {} at t = {:g}: the new particle at ({}, {}) overlaps particle {} "
                        "(particles.injection.on_overlap: error)",
                        add.set, t, xy[0], xy[1], P.id[clash]));
      ++skipped;
      continue;
    }
    P.add(next_id++, add.set, xy[0], xy[1], add.shape.radius, add.n_points);
  }
  return skipped;
}

}  // namespace moldfill::particles
