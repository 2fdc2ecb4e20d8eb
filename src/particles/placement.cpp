#include "particles/placement.h"

#include <cmath>
#include <stdexcept>

namespace moldfill::particles {

std::vector<std::array<double, 2>> place_random(int count, const Region& region, const Circle& shape,
                                                double min_gap, double period, std::mt19937_64& gen,
                                                const std::string& what) {
  const auto &xr = region.x, &yr = region.y;
  if (count > 0 && (xr[1] < xr[0] || yr[1] < yr[0]))
    throw std::invalid_argument(what + ": the region left for particle centres is empty (x in [" +
                                std::to_string(xr[0]) + ", " + std::to_string(xr[1]) + "], y in [" +
                                std::to_string(yr[0]) + ", " + std::to_string(yr[1]) +
                                "]): use a smaller radius or min_gap");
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

}  // namespace moldfill::particles
