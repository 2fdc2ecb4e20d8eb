// figures/run_figures (with io/front_contour and io/last_state, the figures' data): marching
// squares, the last-state file, the PNGs (signature, size, colours, a red pixel where a set-1
// particle is drawn), and the end-of-run and `moldfill figures` paths giving the same pictures.
#include "figures/run_figures.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>

#include "../common/test_util.h"
#include "concentration/concentration.h"
#include "io/output_writer.h"

namespace fs = std::filesystem;
using namespace moldfill;
using namespace moldfill::test;

namespace {

/// A PNG read back with cairo.
class Png {
 public:
  explicit Png(const fs::path& p) : s_(cairo_image_surface_create_from_png(p.string().c_str())) {}
  ~Png() { cairo_surface_destroy(s_); }
  bool ok() const { return cairo_surface_status(s_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s_); }
  int height() const { return cairo_image_surface_get_height(s_); }
  std::array<int, 3> rgb(int x, int y) const {
    const unsigned char* d = cairo_image_surface_get_data(s_);
    const auto px =
        *reinterpret_cast<const std::uint32_t*>(d + y * cairo_image_surface_get_stride(s_) + 4 * x);
    return {int(px >> 16 & 255), int(px >> 8 & 255), int(px & 255)};
  }
  std::size_t n_colours() const {
    std::set<std::uint32_t> c;
    for (int y = 0; y < height(); y += 2)
      for (int x = 0; x < width(); x += 2) {
        const auto v = rgb(x, y);
        c.insert(v[0] << 16 | v[1] << 8 | v[2]);
      }
    return c.size();
  }
  std::size_t count(bool (*pred)(std::array<int, 3>)) const {
    std::size_t n = 0;
    for (int y = 0; y < height(); ++y)
      for (int x = 0; x < width(); ++x) n += pred(rgb(x, y));
    return n;
  }

 private:
  cairo_surface_t* s_;
};

bool is_red(std::array<int, 3> c) { return c[0] > 180 && c[1] < 80 && c[2] < 80; }
bool is_green(std::array<int, 3> c) { return c[1] > 120 && c[0] < 80 && c[2] < 80; }
bool is_white(std::array<int, 3> c) { return c[0] == 255 && c[1] == 255 && c[2] == 255; }

void expect_png(const fs::path& p, std::uintmax_t min_bytes) {
  ASSERT_TRUE(fs::exists(p)) << p;
  const std::string b = read_text(p);
  ASSERT_GE(b.size(), 8u);
  EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
  EXPECT_GT(b.size(), min_bytes) << p;
  const Png png(p);
  ASSERT_TRUE(png.ok()) << p;
  EXPECT_EQ(png.width(), 2400) << p;
  EXPECT_GT(png.n_colours(), 4u) << p << ": looks uniform";
}

figures::RunInfo mold_info() {
  figures::RunInfo info;
  info.name = info.label = "synthetic";
  info.length = 10;
  info.height = 1;
  info.filling = true;
  info.inlet_velocity = 1;
  info.buffer_length = 1;
  info.injection_interval = 1;
  info.particle_radius = 0.025;
  return info;
}

/// Fields of a filling mold on a 401 × 41 lattice: Poiseuille flow with fluid for x < front.
figures::FieldSnapshot poiseuille_snapshot(double front) {
  figures::FieldSnapshot s;
  s.t = 3;
  s.step = 1200;
  s.length = 10, s.height = 1, s.inlet_velocity = 1;
  s.n_cols = 401, s.n_rows = 41;
  for (int J = 0; J < s.n_rows; ++J)
    for (int I = 0; I < s.n_cols; ++I) {
      const double x = I * 10.0 / 400, y = J / 40.0;
      const bool plug = x < 1;
      s.u.push_back(plug ? 1 : 6 * y * (1 - y));
      s.v.push_back(0);
      s.shear_rate.push_back(plug ? 0 : std::abs(6 * (1 - 2 * y)));
      s.phi.push_back(x < front ? 1 : 0);
    }
  s.particles = {{0, 1, 2.0, 0.5, 0.025}, {1, 2, 2.5, 0.3, 0.025}};
  return s;
}

}  // namespace

TEST(Figures, LevelContourOfALinearFieldIsItsLevelLine) {
  // f = x / 2 on a 5 × 3 lattice (dx = 0.25, dy = 0.5): f = 0.3 on x = 0.6
  std::vector<double> f;
  for (int J = 0; J < 3; ++J)
    for (int I = 0; I < 5; ++I) f.push_back(0.125 * I);
  const auto segs = io::level_contour(f, 5, 3, 0.25, 0.5, 0.3);
  ASSERT_EQ(segs.size(), 2u);  // one per cell row
  for (const auto& s : segs) {
    EXPECT_NEAR(s.x0, 0.6, 1e-12);
    EXPECT_NEAR(s.x1, 0.6, 1e-12);
    EXPECT_NEAR(std::abs(s.y1 - s.y0), 0.5, 1e-12);
  }
  // a saddle cell gives two segments; a uniform field none
  EXPECT_EQ(io::level_contour({1, 0, 0, 1}, 2, 2, 1, 1, 0.5).size(), 2u);
  EXPECT_TRUE(io::level_contour(std::vector<double>(15, 1.0), 5, 3, 1, 1, 0.5).empty());
}

TEST(Figures, LastStateFileRoundTrips) {
  TempDir tmp;
  const auto s = poiseuille_snapshot(4);
  const auto path = (tmp.path() / "last_state.bin").string();
  io::write_field_snapshot(path, s);
  const auto r = io::read_field_snapshot(path);
  EXPECT_EQ(r.t, s.t);
  EXPECT_EQ(r.step, s.step);
  EXPECT_EQ(r.n_cols, s.n_cols);
  EXPECT_EQ(r.n_rows, s.n_rows);
  EXPECT_EQ(r.u, s.u);
  EXPECT_EQ(r.shear_rate, s.shear_rate);
  EXPECT_EQ(r.phi, s.phi);
  ASSERT_EQ(r.particles.size(), 2u);
  EXPECT_EQ(r.particles[1].set, 2);
  EXPECT_EQ(r.particles[1].y, 0.3);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << "MFSTATE1 too short";
  EXPECT_THROW(io::read_field_snapshot(path), std::runtime_error);
}

TEST(Figures, ParticlesBySetIsRedWhereTheFirstSetIs) {
  TempDir tmp;
  const auto info = mold_info();
  std::vector<figures::ParticlePanel> panels(3);
  for (int k = 0; k < 3; ++k) {
    panels[k].t = k;
    panels[k].discs.push_back({0, 1, 1.5 + k, 0.5, 0.025});
    if (k > 0) panels[k].discs.push_back({1, 2, 0.5, 0.25, 0.025});
    panels[k].front = {{2.0 + k, 0, 2.2 + k, 0.5}, {2.2 + k, 0.5, 2.0 + k, 1}};
  }
  const fs::path png = tmp.path() / "particles_by_set.png";
  figures::draw_particles_by_set(png.string(), info, panels);
  expect_png(png, 20000);
  const Png img(png);
  for (int k = 0; k < 3; ++k) {
    const auto red = figures::particles_by_set_pixel(info, 3, k, 1.5 + k, 0.5);
    EXPECT_TRUE(is_red(img.rgb(int(red[0]), int(red[1])))) << "panel " << k;
    // nothing drawn half-way between the particle and the front
    const auto empty = figures::particles_by_set_pixel(info, 3, k, 1.5 + k + 0.25, 0.75);
    EXPECT_TRUE(is_white(img.rgb(int(empty[0]), int(empty[1])))) << "panel " << k;
  }
  const auto green = figures::particles_by_set_pixel(info, 3, 2, 0.5, 0.25);
  EXPECT_TRUE(is_green(img.rgb(int(green[0]), int(green[1]))));
  const auto no_green = figures::particles_by_set_pixel(info, 3, 0, 0.5, 0.25);
  EXPECT_FALSE(is_green(img.rgb(int(no_green[0]), int(no_green[1]))));
}

TEST(Figures, SetColoursFollowTheConvention) {
  const auto r = figures::set_colour(1), g = figures::set_colour(2), b = figures::set_colour(3);
  EXPECT_GT(r[0], 0.8);
  EXPECT_LT(r[1], 0.2);
  EXPECT_GT(g[1], 0.5);
  EXPECT_LT(g[0], 0.2);
  EXPECT_GT(b[2], 0.8);
  EXPECT_LT(b[0], 0.2);
  EXPECT_NE(figures::set_colour(4), figures::set_colour(5));
}

TEST(Figures, ShearRateTrajectoriesAndFrontAreDrawn) {
  TempDir tmp;
  const auto info = mold_info();
  const auto snap = poiseuille_snapshot(4.5);
  const fs::path sr = tmp.path() / "shear_rate.png";
  figures::draw_shear_rate(sr.string(), info, snap, 99);
  expect_png(sr, 50000);
  {
    const Png img(sr);
    EXPECT_GT(img.n_colours(), 50u);          // a colour map, not a few flat colours
    EXPECT_GT(img.count(is_white), 100000u);  // the air beyond x = 4.5
  }

  figures::TrajectorySet a{"newtonian", {0.86, 0.08, 0.08}, 0.025, {{{0.5, 0.5}, {2, 0.5}, {3, 0.2}}}};
  figures::TrajectorySet b{"shear-thinning", {0.1, 0.6, 0.1}, 0.025, {{{0.5, 0.5}, {2, 0.6}, {3.5, 0.8}}}};
  const fs::path tr = tmp.path() / "trajectories.png";
  figures::draw_trajectories(tr.string(), info, {a, b}, "two runs");
  expect_png(tr, 10000);
  {
    const Png img(tr);
    EXPECT_GT(img.count(is_red), 500u);
    EXPECT_GT(img.count(is_green), 500u);
  }

  std::vector<figures::FrontRow> rows;
  for (int k = 0; k <= 8; ++k) rows.push_back({0.5 * k, 1 + 0.5 * k, 1 + 0.6 * k, 1 + 0.4 * k});
  const fs::path fr = tmp.path() / "front.png";
  figures::draw_front(fr.string(), {info}, {rows});
  expect_png(fr, 10000);
  EXPECT_GT(Png(fr).count(is_red), 500u);
}

TEST(Figures, RunAndCommandDrawTheSameFigures) {
  TempDir tmp;
  sim::Case c;
  c.name = "fig-run";
  c.nx = 40, c.ny = 4, c.length = 10, c.height = 1;
  c.filling = sim::Filling{};
  c.particles.given = true;
  c.particles.injection = sim::Injection{};
  c.particles.injection->interval = 1;
  c.output.figures = true;
  const mesh::Grid g(c.nx, c.ny, c.length, c.height);
  const std::string out = (tmp.path() / "run").string();
  nlohmann::json resolved = {{"name", "fig-run"},
                             {"domain", {{"length", 10}, {"height", 1}}},
                             {"fluid", {{"model", "newtonian"}, {"viscosity", 1}}},
                             {"filling", {{"inlet_velocity", 1}, {"buffer_length", 1}}},
                             {"particles", {{"radius", 0.025}, {"injection", {{"interval", 1}}}}}};
  {
    io::OutputWriter w(c, g, out, resolved);
    sim::State s;
    s.flow.velocity.assign(2 * g.n_q2_nodes(), 0.0);
    s.flow.pressure.assign(3 * g.n_elements(), 0.0);
    for (int J = 0; J < g.n_q2_rows(); ++J)
      for (int I = 0; I < g.n_q2_cols(); ++I) {
        const auto x = g.q2_node_position(I, J);
        s.flow.velocity[2 * g.q2_node(I, J)] = x[0] < 1 ? 1 : 6 * x[1] * (1 - x[1]);
      }
    for (int k = 0; k <= 4; ++k) {
      s.t = 0.5 * k;
      s.step = 200 * k;
      s.phi = concentration::project_initial_fill(g, 1 + s.t);
      s.front.fluid_volume = 1 + s.t;
      s.front.front_x_center = s.front.front_x_wall = 1 + s.t;
      if (k % 2 == 0) s.particles.add(k, k / 2 + 1, 0.5, 0.5, 0.025, 16);  // a set per unit time
      for (int i = 0; i < s.particles.size(); ++i) {
        s.particles.x[i] += 0.4;
        s.particles.y[i] = 0.5 + 0.1 * std::sin(s.t + i);
      }
      w.on_output(s);
    }
    w.on_finish(s, {});
    figures::FiguresAtFinish(c, out).on_finish(s, {});
  }
  const fs::path figs = fs::path(out) / "figures";
  for (const char* name : {"particles_by_set.png", "trajectories_set1.png", "shear_rate.png", "front.png"})
    expect_png(figs / name, 5000);
  // three panels (t = 0, 1, 2), the set-1 particle red in the last one
  {
    const Png img(figs / "particles_by_set.png");
    const auto info = rundata::run_info(c);
    const auto px = figures::particles_by_set_pixel(info, 3, 2, 0.5 + 5 * 0.4, 0.5 + 0.1 * std::sin(2.0));
    EXPECT_TRUE(is_red(img.rgb(int(px[0]), int(px[1]))));
  }
  std::map<std::string, std::string> first;
  for (const auto& e : fs::directory_iterator(figs))
    if (e.path().extension() == ".png") first[e.path().filename().string()] = read_text(e.path());
  for (const auto& [name, bytes] : first) fs::remove(figs / name);

  EXPECT_EQ(figures::figures_command(out, std::nullopt), 0);
  for (const auto& [name, bytes] : first) {
    ASSERT_TRUE(fs::exists(figs / name)) << name;
    EXPECT_TRUE(read_text(figs / name) == bytes) << name << " differs between the run and `figures`";
  }
  EXPECT_EQ(figures::figures_command(out, out), 0);
  expect_png(figs / "compare_trajectories_set1.png", 5000);
  expect_png(figs / "compare_front.png", 5000);
}

TEST(Figures, CommandRejectsADirectoryWithoutARun) {
  TempDir tmp;
  EXPECT_THROW(figures::figures_command(tmp.path().string(), std::nullopt), std::invalid_argument);
  EXPECT_THROW(figures::figures_command((tmp.path() / "missing").string(), std::nullopt),
               std::invalid_argument);
  // a run in progress (front.csv, no summary.json) is refused with a message naming summary.json
  std::ofstream(tmp.path() / "front.csv") << "t,fluid_volume,front_x_center,front_x_wall\n";
  try {
    figures::figures_command(tmp.path().string(), std::nullopt);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
}
