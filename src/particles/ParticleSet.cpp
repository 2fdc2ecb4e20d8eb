#include "particles/ParticleSet.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace moldfill::particles {

int ParticleSet::add(int id_, int set_, double x_, double y_, double r, int m, Motion mo,
                     std::array<double, 2> vel, double om) {
  id.push_back(id_);
  set.push_back(set_);
  x.push_back(x_);
  y.push_back(y_);
  radius.push_back(r);
  theta.push_back(0);
  u.push_back(vel[0]);
  v.push_back(vel[1]);
  omega.push_back(om);
  u_prev.push_back(0);
  v_prev.push_back(0);
  omega_prev.push_back(0);
  has_history.push_back(0);
  motion.push_back(mo);
  n_points.push_back(m);
  fx.push_back(0);
  fy.push_back(0);
  torque.push_back(0);
  return size() - 1;
}

void ParticleSet::remove(int i) {
  auto erase = [i](auto& vec) { vec.erase(vec.begin() + i); };
  erase(id), erase(set), erase(x), erase(y), erase(radius), erase(theta), erase(u), erase(v), erase(omega);
  erase(u_prev), erase(v_prev), erase(omega_prev), erase(has_history), erase(motion), erase(n_points);
  erase(fx), erase(fy), erase(torque);
}

int default_collocation_points(double radius, double hx, double hy) {
  return std::max(4, static_cast<int>(std::ceil(8 * radius / std::min(hx, hy) - 1e-9)));
}

void advance_positions(ParticleSet& p, double dt, const mesh::Grid& grid) {
  for (int i = 0; i < p.size(); ++i) {
    double du, dv, dw;
    if (p.has_history[i]) {
      du = 1.5 * p.u[i] - 0.5 * p.u_prev[i];
      dv = 1.5 * p.v[i] - 0.5 * p.v_prev[i];
      dw = 1.5 * p.omega[i] - 0.5 * p.omega_prev[i];
    } else {
      du = p.u[i], dv = p.v[i], dw = p.omega[i];
    }
    p.x[i] = grid.wrap_x(p.x[i] + dt * du);
    p.y[i] += dt * dv;
    p.theta[i] += dt * dw;
    p.u_prev[i] = p.u[i];
    p.v_prev[i] = p.v[i];
    p.omega_prev[i] = p.omega[i];
    p.has_history[i] = 1;
  }
}

ContactReport detect_contacts(const ParticleSet& p, const mesh::Grid& grid) {
  ContactReport r;
  const int n = p.size();
  if (n == 0) return r;
  double r_max = 0;  // the largest half extent: centres farther apart than 2 r_max cannot touch
  for (int i = 0; i < n; ++i) {
    const auto e = p.shape(i).half_extent();
    r_max = std::max({r_max, e[0], e[1]});
  }
  const double cell = 2 * r_max;
  const int ncx = std::max(1, static_cast<int>(grid.length() / cell));
  const int ncy = std::max(1, static_cast<int>(grid.height() / cell));
  const double cx = grid.length() / ncx, cy = grid.height() / ncy;
  auto cell_of = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>(std::floor(x / cx)), 0, ncx - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y / cy)), 0, ncy - 1);
    return std::array<int, 2>{i, j};
  };
  std::unordered_map<long, std::vector<int>> cells;
  for (int i = 0; i < n; ++i) {
    const auto c = cell_of(p.x[i], p.y[i]);
    cells[static_cast<long>(c[1]) * ncx + c[0]].push_back(i);
  }
  const double period = x_period(grid);
  for (int i = 0; i < n; ++i) {
    const auto c = cell_of(p.x[i], p.y[i]);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        int ci = c[0] + di;
        const int cj = c[1] + dj;
        if (cj < 0 || cj >= ncy) continue;
        if (grid.periodic_x()) {
          ci = (ci + ncx) % ncx;
        } else if (ci < 0 || ci >= ncx) {
          continue;
        }
        if (ncx < 3 && di != 0 && grid.periodic_x() && ((c[0] + di + ncx) % ncx == c[0])) continue;
        const auto it = cells.find(static_cast<long>(cj) * ncx + ci);
        if (it == cells.end()) continue;
        for (int j : it->second) {
          if (j <= i) continue;
          const double depth = -gap(p.shape(i), p.shape(j), separation(p.centre(i), p.centre(j), period));
          if (depth > 0) {
            ++r.overlaps;
            r.worst_overlap = std::max(r.worst_overlap, depth);
            r.overlapping_pairs.push_back({p.id[i], p.id[j]});
          }
        }
      }
  }
  // a pair may be seen twice when few periodic cells alias; count each pair once
  std::sort(r.overlapping_pairs.begin(), r.overlapping_pairs.end());
  r.overlapping_pairs.erase(std::unique(r.overlapping_pairs.begin(), r.overlapping_pairs.end()),
                            r.overlapping_pairs.end());
  r.overlaps = static_cast<int>(r.overlapping_pairs.size());
  for (int i = 0; i < n; ++i) {
    const auto wall = p.shape(i).wall_gaps(p.y[i], grid.height());
    const double depth = std::max(-wall.bottom, -wall.top);
    if (depth > 0) {
      ++r.wall_penetrations;
      r.worst_penetration = std::max(r.worst_penetration, depth);
    }
  }
  return r;
}

}  // namespace moldfill::particles
