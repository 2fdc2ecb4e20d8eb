#include "io/last_state.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>

namespace moldfill::io {

FieldSnapshot field_snapshot(const NodalFields& f, double t, int step, double length, double height,
                             double inlet_velocity, const particles::ParticleSet& p) {
  FieldSnapshot s;
  s.t = t;
  s.step = step;
  s.length = length;
  s.height = height;
  s.inlet_velocity = inlet_velocity;
  s.n_cols = f.n_cols;
  s.n_rows = f.n_rows;
  s.u = f.u;
  s.v = f.v;
  s.shear_rate = f.shear_rate;
  s.phi = f.phi.empty() ? std::vector<double>(f.n_points(), 1.0) : f.phi;
  s.ys = f.ys;
  s.temperature = f.temperature;
  for (int i = 0; i < p.size(); ++i) s.particles.push_back({p.id[i], p.set[i], p.x[i], p.y[i], p.radius[i]});
  return s;
}

std::pair<int, double> FieldSnapshot::row_at(double y) const {
  if (ys.empty()) {  // (the arithmetic of the uniform lattice, kept to the bit)
    const double dy = height / (n_rows - 1);
    const double fj = std::clamp(y / dy, 0.0, n_rows - 1.0);
    const int J = std::min(static_cast<int>(fj), n_rows - 2);
    return {J, fj - J};
  }
  y = std::clamp(y, ys.front(), ys.back());
  const int J =
      std::clamp(static_cast<int>(std::upper_bound(ys.begin(), ys.end(), y) - ys.begin()) - 1, 0, n_rows - 2);
  return {J, (y - ys[J]) / (ys[J + 1] - ys[J])};
}

// The lattice of s resampled on uniform rows as fine as its finest row spacing (at most 8 n_rows
// rows, so that very thin wall rows, of little area, do not make it huge): each column's values
// linearly interpolated in y (the lattice's own interpolant), so that lattice points count alike
// for the area again.
FieldSnapshot on_uniform_rows(const FieldSnapshot& s) {
  double finest = s.height;
  for (int J = 0; J + 1 < s.n_rows; ++J) finest = std::min(finest, s.ys[J + 1] - s.ys[J]);
  FieldSnapshot r = s;
  r.ys.clear();
  r.n_rows = static_cast<int>(std::min(std::ceil(s.height / finest * (1 - 1e-12)) + 1, 8.0 * s.n_rows));
  const std::size_t n = static_cast<std::size_t>(r.n_cols) * r.n_rows;
  for (auto* f : {&r.u, &r.v, &r.shear_rate, &r.phi}) f->assign(n, 0.0);
  if (!s.temperature.empty()) r.temperature.assign(n, 0.0);
  for (int J = 0; J < r.n_rows; ++J) {
    const auto [j, b] = s.row_at(J == r.n_rows - 1 ? s.height : J * (s.height / (r.n_rows - 1)));
    for (int I = 0; I < r.n_cols; ++I) {
      const std::size_t k = I + static_cast<std::size_t>(r.n_cols) * J,
                        lo = I + static_cast<std::size_t>(s.n_cols) * j, hi = lo + s.n_cols;
      r.u[k] = (1 - b) * s.u[lo] + b * s.u[hi];
      r.v[k] = (1 - b) * s.v[lo] + b * s.v[hi];
      r.shear_rate[k] = (1 - b) * s.shear_rate[lo] + b * s.shear_rate[hi];
      r.phi[k] = (1 - b) * s.phi[lo] + b * s.phi[hi];
      if (!s.temperature.empty()) r.temperature[k] = (1 - b) * s.temperature[lo] + b * s.temperature[hi];
    }
  }
  return r;
}

namespace {
constexpr char kSnapshotMagic[9] = "MFSTATE1";
constexpr char kGradedSnapshotMagic[9] = "MFSTATE2";  // + the rows' y
constexpr char kTemperatureTag[9] = "MFTEMP01";       // thermal runs: θ after the particles

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_all(std::string& out, const std::vector<T>& v) {
  if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

class Reader {
 public:
  Reader(std::string bytes, std::string path) : b_(std::move(bytes)), path_(std::move(path)) {}
  template <class T>
  T get() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  template <class T>
  std::vector<T> get_all(std::size_t n) {
    std::vector<T> v(n);
    if (n) take(v.data(), n * sizeof(T));
    return v;
  }
  std::size_t remaining() const { return b_.size() - at_; }
  void take(void* dst, std::size_t n) {
    if (at_ + n > b_.size()) throw std::runtime_error("'" + path_ + "' is truncated");
    std::memcpy(dst, b_.data() + at_, n);
    at_ += n;
  }

 private:
  std::string b_, path_;
  std::size_t at_ = 0;
};

}  // namespace

void write_field_snapshot(const std::string& path, const FieldSnapshot& s) {
  const std::size_t n = s.n_points();
  if (s.u.size() != n || s.v.size() != n || s.shear_rate.size() != n || s.phi.size() != n)
    throw std::invalid_argument("last state: the fields do not have " + std::to_string(n) + " points");
  if (!s.ys.empty() && s.ys.size() != static_cast<std::size_t>(s.n_rows))
    throw std::invalid_argument("last state: " + std::to_string(s.ys.size()) + " row positions for " +
                                std::to_string(s.n_rows) + " rows");
  std::string out;
  out.append(s.ys.empty() ? kSnapshotMagic : kGradedSnapshotMagic, 8);
  put(out, static_cast<std::int32_t>(s.step));
  put(out, static_cast<std::int32_t>(s.n_cols));
  put(out, static_cast<std::int32_t>(s.n_rows));
  put(out, static_cast<std::int32_t>(s.particles.size()));
  put(out, s.t), put(out, s.length), put(out, s.height), put(out, s.inlet_velocity);
  put_all(out, s.ys);
  put_all(out, s.u), put_all(out, s.v), put_all(out, s.shear_rate), put_all(out, s.phi);
  for (const auto& d : s.particles) put(out, static_cast<std::int32_t>(d.id));
  for (const auto& d : s.particles) put(out, static_cast<std::int32_t>(d.set));
  for (const auto& d : s.particles) put(out, d.x);
  for (const auto& d : s.particles) put(out, d.y);
  for (const auto& d : s.particles) put(out, d.r);
  if (!s.temperature.empty()) {
    if (s.temperature.size() != n)
      throw std::invalid_argument("last state: the temperature does not have " + std::to_string(n) +
                                  " points");
    out.append(kTemperatureTag, 8);
    put_all(out, s.temperature);
  }
  write_file_atomically(path, out);
}

FieldSnapshot read_field_snapshot(const std::string& path) {
  Reader r(read_file(path), path);
  char magic[8];
  r.take(magic, 8);
  const bool graded = std::memcmp(magic, kGradedSnapshotMagic, 8) == 0;
  if (!graded && std::memcmp(magic, kSnapshotMagic, 8) != 0)
    throw std::runtime_error("'" + path + "' is not a moldfill last-state file");
  FieldSnapshot s;
  s.step = r.get<std::int32_t>();
  s.n_cols = r.get<std::int32_t>();
  s.n_rows = r.get<std::int32_t>();
  const int n_particles = r.get<std::int32_t>();
  if (s.n_cols < 0 || s.n_rows < 0 || n_particles < 0) throw std::runtime_error("'" + path + "' is corrupt");
  s.t = r.get<double>();
  s.length = r.get<double>();
  s.height = r.get<double>();
  s.inlet_velocity = r.get<double>();
  if (graded) {
    s.ys = r.get_all<double>(s.n_rows);
    // strictly increasing from 0 to the height
    const bool increasing =
        std::adjacent_find(s.ys.begin(), s.ys.end(), std::greater_equal<>()) == s.ys.end();
    if (s.n_rows < 2 || !increasing || s.ys.front() != 0 ||
        !(std::abs(s.ys.back() - s.height) <= 1e-12 * s.height))
      throw std::runtime_error("'" + path +
                               "' is corrupt (the lattice rows' y do not increase from 0 to the height)");
  }
  const std::size_t n = s.n_points();
  s.u = r.get_all<double>(n);
  s.v = r.get_all<double>(n);
  s.shear_rate = r.get_all<double>(n);
  s.phi = r.get_all<double>(n);
  const auto id = r.get_all<std::int32_t>(n_particles), set = r.get_all<std::int32_t>(n_particles);
  const auto x = r.get_all<double>(n_particles), y = r.get_all<double>(n_particles),
             rad = r.get_all<double>(n_particles);
  for (int i = 0; i < n_particles; ++i) s.particles.push_back({id[i], set[i], x[i], y[i], rad[i]});
  if (r.remaining() > 0) {
    char tag[8];
    r.take(tag, 8);
    if (std::memcmp(tag, kTemperatureTag, 8) != 0)
      throw std::runtime_error("'" + path + "' is corrupt (trailing bytes)");
    s.temperature = r.get_all<double>(n);
  }
  return s;
}

}  // namespace moldfill::io
