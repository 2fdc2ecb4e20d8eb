// Outputs on graded rows (mesh.wall_cell, docs/method.md "Graded rows"): the last state keeps the
// rows' true y (and the files of earlier versions without them stay readable), probes and lines
// sample the true rows, the shear-rate figure is resampled on them, and the shear statistics of
// `analyze` weight each lattice point with its area, so that a graded run and a uniform run of the
// same flow agree.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "../common/sim_util.h"
#include "../common/test_util.h"
#include "analysis/analysis.h"
#include "figures/run_figures.h"
#include "io/last_state.h"
#include "io/output_writer.h"
#include "sim/Simulation.h"

namespace fs = std::filesystem;
using namespace moldfill;
using namespace moldfill::test;

namespace {

/// A snapshot of u = 1, v = 0 (no arrows), γ̇ = 6 |1 − 2y| (linear between lattice rows, so that
/// bilinear interpolation is exact on any rows with one at y = 1/2), fluid for x < 2.5, on the
/// lattice rows ys of [0, 4] × [0, 1] (uniform: ys empty, n_rows rows).
rundata::FieldSnapshot kinked_snapshot(const std::vector<double>& ys, int n_rows) {
  rundata::FieldSnapshot s;
  s.t = 1, s.step = 10, s.length = 4, s.height = 1, s.inlet_velocity = 1;
  s.n_cols = 81, s.n_rows = n_rows, s.ys = ys;
  for (int J = 0; J < n_rows; ++J)
    for (int I = 0; I < s.n_cols; ++I) {
      const double x = I * 0.05, y = s.row_y(J);
      s.u.push_back(1), s.v.push_back(0);
      s.shear_rate.push_back(6 * std::abs(1 - 2 * y));
      s.phi.push_back(x < 2.5 ? 1 : 0);
    }
  return s;
}

std::vector<double> lattice_rows(const mesh::Grid& g) { return {g.q2_row_ys().begin(), g.q2_row_ys().end()}; }

/// A channel 2 × 1 periodic in x with a fixed disk, driven by a body force, shear-thinning: the
/// same flow on uniform rows (wall_cell absent) and on graded rows.
sim::Case channel(int ny, std::optional<double> wall_cell, double R) {
  sim::Case c;
  c.name = "graded-channel";
  c.length = 2, c.height = 1, c.nx = 40, c.ny = ny, c.periodic_x = true, c.wall_cell = wall_cell;
  c.fluid = rheology::CarreauYasuda{.eta0 = 1, .eta_inf = 0, .lambda = 1, .n = 0.5, .a = 2};
  c.body_force = {12, 0};
  c.time.end = 0;
  c.output.fields = c.output.figures = false;
  c.boundaries.bottom = side(stokes::BcType::no_slip);
  c.boundaries.top = side(stokes::BcType::no_slip);
  c.particles.given = true;
  auto d = disk(1.0, 0.5, R);
  d.motion = sim::Motion::prescribed;
  if (R > 0) c.particles.list = {d};
  c.particles.collocation_points = 16;
  return c;
}

rundata::FieldSnapshot solved_snapshot(const sim::Case& c) {
  sim::Simulation s(c);
  s.run({});
  const auto f = io::nodal_fields(c, s.grid(), s.state());
  return io::field_snapshot(f, s.state().t, s.state().step, c.length, c.height, 0, s.state().particles);
}

}  // namespace

TEST(GradedOutputs, LastStateKeepsTheRowPositions) {
  TempDir tmp;
  const mesh::Grid g(4, 6, 4.0, 1.0, false, 0.05);
  auto s = kinked_snapshot(lattice_rows(g), g.n_q2_rows());
  s.particles = {{3, 1, 1.0, 0.02, 0.01}};
  const auto path = (tmp.path() / "last_state.bin").string();
  io::write_field_snapshot(path, s);
  const auto r = io::read_field_snapshot(path);
  EXPECT_EQ(r.ys, s.ys);
  EXPECT_EQ(r.shear_rate, s.shear_rate);
  EXPECT_EQ(r.particles.at(0).y, 0.02);
  // the row lookup: on a row, between rows (the fraction of the true spacing), outside (clamped)
  EXPECT_EQ(r.row_at(g.q2_row_y(3)), std::make_pair(3, 0.0));
  const double mid = 0.25 * g.q2_row_y(1) + 0.75 * g.q2_row_y(2);
  EXPECT_EQ(r.row_at(mid).first, 1);
  EXPECT_NEAR(r.row_at(mid).second, 0.75, 1e-12);
  EXPECT_EQ(r.row_at(-1), std::make_pair(0, 0.0));
  EXPECT_EQ(r.row_at(2), std::make_pair(g.n_q2_rows() - 2, 1.0));
  // rows that do not increase from 0 to the height are a damaged file
  for (const auto& [J, y] :
       std::vector<std::pair<int, double>>{{2, s.ys[1] - 1e-3}, {2, s.ys[1]}, {12, 0.99}}) {
    auto bad = s;
    bad.ys[J] = y;
    io::write_field_snapshot(path, bad);
    EXPECT_THROW(io::read_field_snapshot(path), std::runtime_error) << J << " " << y;
  }
  // as many rows as the lattice has, or the writer refuses
  s.ys.pop_back();
  EXPECT_THROW(io::write_field_snapshot(path, s), std::invalid_argument);
}

// The layout of earlier versions (MFSTATE1, no row positions), written byte by byte here: read as
// uniform rows.
TEST(GradedOutputs, LastStateOfEarlierVersionsIsReadAsUniformRows) {
  TempDir tmp;
  std::string b = "MFSTATE1";
  auto put = [&](auto v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(std::int32_t{5}), put(std::int32_t{2}), put(std::int32_t{3}), put(std::int32_t{1});
  put(0.5), put(1.0), put(2.0), put(1.0);  // t, length, height, inlet velocity
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 6; ++k) put(10.0 * f + k);  // u, v, shear rate, phi
  put(std::int32_t{7}), put(std::int32_t{2}), put(0.5), put(1.5), put(0.1);
  const auto path = (tmp.path() / "old.bin").string();
  std::ofstream(path, std::ios::binary) << b;
  const auto s = io::read_field_snapshot(path);
  EXPECT_TRUE(s.ys.empty());
  EXPECT_EQ(s.n_rows, 3);
  EXPECT_EQ(s.row_y(2), 2.0);
  EXPECT_EQ(s.row_at(1.5), std::make_pair(1, 0.5));
  EXPECT_EQ(s.shear_rate[4], 24.0);
  EXPECT_EQ(s.particles.at(0).id, 7);
  EXPECT_EQ(s.particles.at(0).y, 1.5);
  // and the committed runs of earlier versions
  const auto committed =
      io::read_field_snapshot(MOLDFILL_SOURCE_DIR "/docs/runs/paper-newtonian/figures/last_state.bin");
  EXPECT_TRUE(committed.ys.empty());
  EXPECT_EQ(committed.n_rows, 81);  // 2 ny + 1, ny = 40
  rundata::RunInfo info;
  info.buffer_length = 1;
  EXPECT_GT(analysis::shear_stats(committed, info).n_points, 10000);
}

// u = (y², x y): Q2 holds it exactly, so a probe anywhere (on row edges, row middles, in between)
// reads the exact value only when the location and the evaluation take the true rows.
TEST(GradedOutputs, ProbesAndLinesSampleTheTrueRows) {
  const mesh::Grid g(6, 8, 3.0, 1.0, false, 0.02);
  ASSERT_TRUE(g.graded());
  sim::Case c;
  c.nx = 6, c.ny = 8, c.length = 3, c.height = 1, c.wall_cell = 0.02;
  c.output.probes = {{1.3, g.y_edge(1)}, {0.7, g.q2_row_y(3)}, {2.9, 0.013}};
  c.output.lines = {{.from = {1.1, 0}, .to = {1.1, 1}, .n = 23}};
  sim::State s;
  s.flow = q2_interpolate(g, [](double x, double y) { return std::array<double, 2>{y * y, x * y}; });
  const auto points = io::probe_points(c.output);
  ASSERT_EQ(points.size(), 26u);
  for (const auto& p : points) {
    const auto v = io::sample_point(c, g, s, p.x, p.y);
    EXPECT_NEAR(v.u, p.y * p.y, 1e-13) << p.name;
    EXPECT_NEAR(v.v, p.x * p.y, 1e-13) << p.name;
    // γ̇² = 2 ux² + 2 vy² + (uy + vx)² = 2 x² + 9 y²
    EXPECT_NEAR(v.shear_rate, std::sqrt(2 * p.x * p.x + 9 * p.y * p.y), 1e-12) << p.name;
  }
}

// The same field on graded and on uniform rows gives the same picture: the raster samples the
// lattice at the pixels' true y (drawn row by row, the graded rows would stretch the wall layers).
TEST(GradedOutputs, ShearRateFigureIsResampledOnTheTrueRows) {
  TempDir tmp;
  const mesh::Grid g(80, 20, 4.0, 1.0, false, 0.0125);
  const auto graded = kinked_snapshot(lattice_rows(g), g.n_q2_rows());
  const auto uniform = kinked_snapshot({}, 41);
  figures::RunInfo info;
  info.name = info.label = "graded";
  info.length = 4, info.height = 1, info.filling = false;
  const auto a = (tmp.path() / "graded.png").string(), b = (tmp.path() / "uniform.png").string();
  figures::draw_shear_rate(a, info, graded, 100);
  figures::draw_shear_rate(b, info, uniform, 100);
  cairo_surface_t* pa = cairo_image_surface_create_from_png(a.c_str());
  cairo_surface_t* pb = cairo_image_surface_create_from_png(b.c_str());
  ASSERT_EQ(cairo_image_surface_get_height(pa), cairo_image_surface_get_height(pb));
  const int w = cairo_image_surface_get_width(pa), h = cairo_image_surface_get_height(pa);
  const int stride = cairo_image_surface_get_stride(pa);
  const unsigned char *da = cairo_image_surface_get_data(pa), *db = cairo_image_surface_get_data(pb);
  long differ = 0, coloured = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint32_t ca, cb;
      std::memcpy(&ca, da + y * stride + 4 * x, 4);
      std::memcpy(&cb, db + y * stride + 4 * x, 4);
      for (int k = 0; k < 3; ++k)
        differ += std::abs(int(ca >> 8 * k & 255) - int(cb >> 8 * k & 255)) > 2 ? 1 : 0;
      coloured += (ca & 0xffffff) != 0xffffff;
    }
  cairo_surface_destroy(pa);
  cairo_surface_destroy(pb);
  EXPECT_GT(coloured, 500000);
  EXPECT_LT(differ, 200) << "of " << 3L * w * h << " channels";
}

// γ̇ = 6 |1 − 2y| is spread evenly over [0, 6] by area: mean 3, median 3, p90 5.4 on any rows; the
// resampling of very thin wall rows stays within 8 times the lattice's rows.
TEST(GradedOutputs, ShearStatisticsAreOfTheAreaOnAnyRows) {
  for (const double wall : {0.0125, 1e-5}) {
    SCOPED_TRACE(wall);
    const mesh::Grid g(80, 20, 4.0, 1.0, false, wall);
    const auto s = kinked_snapshot(lattice_rows(g), g.n_q2_rows());
    rundata::RunInfo info;
    info.buffer_length = 0;
    const auto st = analysis::shear_stats(s, info);
    EXPECT_NEAR(st.mean, 3, 0.02);
    EXPECT_NEAR(st.p50, 3, 0.02);
    EXPECT_NEAR(st.p90, 5.4, 0.02);
    EXPECT_LE(st.n_points, 8 * s.n_rows * 50);  // 50 fluid columns (x < 2.5)
    EXPECT_GT(std::abs(analysis::shear_stats(s, info, false).mean - 3), 0.3);
  }
}

// A uniform run (40 × 40) and a graded run (40 × 74, rows from 0.00625 at the walls to 0.0248 at the
// centre line) of the same shear-thinning channel flow, without and with a fixed disk: the
// area-weighted statistics agree within 3 % (measured: 1.8 % at most); counted point by point, the
// graded lattice's crowded wall rows (the largest γ̇) shift the mean and the percentiles by 10 % and
// more (measured: 22–79 %).
TEST(GradedOutputs, AreaWeightedShearStatisticsAgreeWithTheUniformRun) {
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  for (const double R : {0.0, 0.1}) {
    SCOPED_TRACE(R);
    const auto uniform = solved_snapshot(channel(40, std::nullopt, R));
    const auto graded = solved_snapshot(channel(74, 0.00625, R));
    ASSERT_TRUE(uniform.ys.empty());
    ASSERT_FALSE(graded.ys.empty());
    rundata::RunInfo info;
    info.buffer_length = 0;
    const auto u = analysis::shear_stats(uniform, info), w = analysis::shear_stats(graded, info),
               p = analysis::shear_stats(graded, info, /*area_weighted=*/false);
    std::printf(
        "R = %g, uniform / graded / graded by point: mean %.4f %.4f %.4f, p50 %.4f %.4f %.4f, "
        "p90 %.4f %.4f %.4f\n",
        R, u.mean, w.mean, p.mean, u.p50, w.p50, p.p50, u.p90, w.p90, p.p90);
    EXPECT_LT(rel(w.mean, u.mean), 0.03);
    EXPECT_LT(rel(w.p50, u.p50), 0.03);
    EXPECT_LT(rel(w.p90, u.p90), 0.03);
    EXPECT_GT(std::max({rel(p.mean, u.mean), rel(p.p50, u.p50), rel(p.p90, u.p90)}), 0.1);
    // the histogram is of the area too: the fractions above γ̇ = 10^0.5 agree
    double fw = 0, fu = 0, fp = 0;
    for (std::size_t b = 0; b < u.fraction.size(); ++b)
      if (u.log10_edges[b] >= 0.5 - 1e-9) fw += w.fraction[b], fu += u.fraction[b], fp += p.fraction[b];
    EXPECT_NEAR(fw, fu, 0.03);
    EXPECT_GT(std::abs(fp - fu), 0.05);
  }
}
