// analysis/: every number of `moldfill analyze` on a small synthetic run whose values are worked
// out by hand in the comments (L = 10, H = 1, d = 1, R = 0.025 so one diameter D = 0.05), and the
// command itself on the same run written as files.
#include "analysis/analysis.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "../common/test_util.h"
#include "app/analyze.h"

namespace fs = std::filesystem;
using namespace moldfill;
using namespace moldfill::test;

namespace {

rundata::RunData synthetic_run() {
  rundata::RunData d;
  d.info.name = "synthetic";
  d.info.label = "synthetic (newtonian)";
  d.info.length = 10;
  d.info.height = 1;
  d.info.filling = true;
  d.info.inlet_velocity = 1;
  d.info.buffer_length = 1;
  d.info.injection_interval = 1;
  d.info.particle_radius = 0.025;
  // t = 4: bottom wall (y = 0.03 ≤ D): x 8.5, 7.5 (set 1), 5.5 (set 2, at the wall since t = 3:
  // injected there), 4.5 (set 2), 2.0 (set 3) and one in the buffer zone (x = 0.5, set 3); top wall
  // (y = 0.96): x 3.2, 3.6, 3.4 for sets 1, 2, 3; the core section [6, 7): five particles
  const std::vector<rundata::ParticleRow> t4 = {
      {4, 0, 1, 8.5, 0.03},  {4, 1, 1, 7.5, 0.03}, {4, 2, 1, 6.2, 0.9},   {4, 3, 2, 5.5, 0.03},
      {4, 4, 2, 4.5, 0.03},  {4, 5, 3, 2.0, 0.03}, {4, 6, 3, 0.5, 0.03},  {4, 7, 1, 3.2, 0.96},
      {4, 8, 2, 3.6, 0.96},  {4, 9, 3, 3.4, 0.96}, {4, 10, 2, 6.4, 0.25}, {4, 11, 3, 6.5, 0.6},
      {4, 12, 3, 6.6, 0.45}, {4, 13, 2, 6.8, 0.2}};
  // t = 3: every particle in the core one unit upstream, but ids 3 and 6 already at the wall
  for (const auto& p : t4)
    d.particles.push_back(p.id == 3 || p.id == 6 ? rundata::ParticleRow{3, p.id, p.set, p.x - 1, 0.03}
                                                 : rundata::ParticleRow{3, p.id, p.set, p.x - 1, 0.5});
  // the set-1 x at t = 3 are 7.5, 6.5, 5.2, 2.2
  d.particles.insert(d.particles.end(), t4.begin(), t4.end());
  d.front = {{3, 4, 7.0, 3.5}, {4, 5, 9.0, 8.6}};
  return d;
}

}  // namespace

TEST(Analysis, SpearmanAndQuantile) {
  EXPECT_DOUBLE_EQ(analysis::spearman({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(analysis::spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // 1 − 6 Σd² / (n (n² − 1)) with d = (0, 1, −1): 1 − 12 / 24
  EXPECT_NEAR(analysis::spearman({3, 6, 4}, {1, 2, 3}), 0.5, 1e-14);
  // ties: ranks (5, 4, 3, 2, 1) against (1.5, 1.5, 3.5, 3.5, 5): −9 / √90
  EXPECT_NEAR(analysis::spearman({8.5, 7.5, 5.5, 4.5, 2}, {1, 1, 2, 2, 3}), -9 / std::sqrt(90.0), 1e-14);
  EXPECT_TRUE(std::isnan(analysis::spearman({1, 2}, {1, 2})));
  EXPECT_TRUE(std::isnan(analysis::spearman({1, 2, 3}, {5, 5, 5})));
  EXPECT_DOUBLE_EQ(analysis::quantile({7.5, 8.5}, 0.1), 7.6);
  EXPECT_DOUBLE_EQ(analysis::quantile({1, 2, 3, 4, 5}, 0.5), 3);
}

TEST(Analysis, DiscAreaBetweenLines) {
  const double r = 0.025, a = M_PI * r * r;
  EXPECT_NEAR(analysis::disc_area_between(0.5, r, 0.0, 1.0), a, 1e-16);
  EXPECT_NEAR(analysis::disc_area_between(0.1, r, 0.0, 0.1), 0.5 * a, 1e-16);
  EXPECT_NEAR(analysis::disc_area_between(0.1, r, 0.2, 0.3), 0.0, 1e-16);
  // a cap of height r/2: r² acos(1/2) − (r/2) √(r² − r²/4)
  EXPECT_NEAR(analysis::disc_area_between(0.0, r, 0.5 * r, 1.0),
              r * r * std::acos(0.5) - 0.5 * r * std::sqrt(0.75 * r * r), 1e-16);
}

TEST(Analysis, FirstSetNearFront) {
  const auto nf = analysis::first_set_near_front(synthetic_run());
  ASSERT_EQ(nf.size(), 2u);
  // t = 3, front 7: set-1 x 7.5, 6.5, 5.2, 2.2 → 7.5 and 6.5 within x ≥ 6
  EXPECT_EQ(nf[0].n_first_set, 4);
  EXPECT_EQ(nf[0].n_near, 2);
  // t = 4, front 9: set-1 x 8.5, 7.5, 6.2, 3.2 → only 8.5 within x ≥ 8
  EXPECT_EQ(nf[1].n_first_set, 4);
  EXPECT_EQ(nf[1].n_near, 1);
  EXPECT_DOUBLE_EQ(nf[1].fraction, 0.25);
}

TEST(Analysis, WallOrderAndBands) {
  const auto w = analysis::wall_order(synthetic_run(), 4);
  // bottom: x 8.5, 7.5, 4.5, 2.0 for sets 1, 1, 2, 3 (id 3, injected at the wall, and the
  // buffer-zone id 6 left out): ranks (4, 3, 2, 1) against (1.5, 1.5, 3, 4), deviations
  // (1.5, 0.5, −0.5, −1.5) and (−1, −1, 0.5, 1.5): −4.5 / √(5 · 4.5) = −3 / √10 (older further out)
  EXPECT_EQ(w.n_bottom, 4);
  EXPECT_EQ(w.n_top, 3);
  EXPECT_EQ(w.n_started_near_wall, 1);  // id 3 (id 6 is in the buffer zone)
  EXPECT_NEAR(w.rank_corr_bottom, -3 / std::sqrt(10.0), 1e-12);
  // top: x 3.2, 3.6, 3.4 for sets 1, 2, 3: 1 − 6 (0 + 1 + 1) / 24
  EXPECT_NEAR(w.rank_corr_top, 0.5, 1e-12);
  // pairs of different sets against "older nearer the gate": bottom all 5, top 1 of 3
  EXPECT_NEAR(w.discordant_pairs, 6.0 / 8.0, 1e-12);
  const auto it = std::find_if(w.bands.begin(), w.bands.end(),
                               [](const analysis::WallBand& b) { return b.wall == "bottom" && b.set == 1; });
  ASSERT_NE(it, w.bands.end());
  EXPECT_EQ(it->n, 2);
  EXPECT_NEAR(it->x_p10, 7.6, 1e-12);
  EXPECT_NEAR(it->x_p90, 8.4, 1e-12);
  EXPECT_NEAR(it->width(), 0.8, 1e-12);
}

TEST(Analysis, NewerInTheCore) {
  const auto c = analysis::newer_in_core(synthetic_run(), 4, 1.0);
  // only the section [6, 7) has ≥ 5 particles: y = 0.9, 0.25, 0.6, 0.45, 0.2, so |y − 1/2| =
  // (0.4, 0.25, 0.1, 0.05, 0.3) for sets (1, 2, 3, 3, 2): ranks (5, 3, 2, 1, 4) against
  // (1, 2.5, 4.5, 4.5, 2.5), deviations (2, 0, −1, −2, 1) and (−2, −0.5, 1.5, 1.5, −0.5): −9 / √(10 · 9)
  ASSERT_EQ(c.n_slices_used, 1);
  EXPECT_EQ(c.n_slices_negative, 1);
  EXPECT_NEAR(c.mean_rank_corr, -9 / std::sqrt(90.0), 1e-12);
  EXPECT_EQ(c.slices.size(), 9u);  // [2, 3) … [8, 9) and the buffer-zone particle's [0, 1)
}

TEST(Analysis, ConcentrationProfile) {
  const auto p = analysis::concentration_profile(synthetic_run(), 4, 2.0, 0.5, 10);
  // one disc (x = 2, y = 0.03) in x ∈ [1.75, 2.25], wholly inside the strip [0, 0.1]
  EXPECT_EQ(p.n_particles, 1);
  EXPECT_NEAR(p.area_fraction[0], M_PI * 0.025 * 0.025 / (0.5 * 0.1), 1e-14);
  for (int k = 1; k < 10; ++k) EXPECT_EQ(p.area_fraction[k], 0.0);
}

TEST(Analysis, WallArrivals) {
  const auto arr = analysis::wall_arrivals(synthetic_run());
  // ids 3 and 6 are at the wall from their first output (t = 3); at t = 4 ids 0, 1, 4, 5 (bottom)
  // and 7, 8, 9 (top) arrive from the core; 2 and 10-13 never come near
  ASSERT_EQ(arr.size(), 9u);
  EXPECT_EQ(arr[0].id, 3);
  EXPECT_TRUE(arr[0].started_near_wall);
  EXPECT_EQ(arr[1].id, 6);
  EXPECT_TRUE(arr[1].started_near_wall);
  EXPECT_EQ(arr[2].id, 0);
  EXPECT_FALSE(arr[2].started_near_wall);
  EXPECT_DOUBLE_EQ(arr[2].t, 4);
  EXPECT_DOUBLE_EQ(arr[2].t_first, 3);
  EXPECT_EQ(arr[2].wall, "bottom");
  EXPECT_EQ(arr[8].id, 9);
  EXPECT_EQ(arr[8].wall, "top");
  EXPECT_FALSE(arr[8].started_near_wall);
}

TEST(Analysis, ShearStatisticsOverTheFluid) {
  // γ̇ = x on an 11 × 3 lattice of [0, 1]²; air (φ = 0) for x > 0.75, no buffer zone
  rundata::FieldSnapshot s;
  s.length = s.height = 1;
  s.n_cols = 11, s.n_rows = 3;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 11; ++i) {
      s.shear_rate.push_back(0.1 * i);
      s.phi.push_back(i <= 7 ? 1.0 : 0.0);
      s.u.push_back(0);
      s.v.push_back(0);
    }
  rundata::RunInfo info;
  info.buffer_length = 0;
  const auto st = analysis::shear_stats(s, info);
  EXPECT_EQ(st.n_points, 24);
  EXPECT_NEAR(st.mean, 0.35, 1e-14);
  EXPECT_NEAR(st.p50, 0.35, 1e-14);
  EXPECT_NEAR(st.max, 0.7, 1e-14);
  double total = 0;
  for (const double f : st.fraction) total += f;
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(Analysis, ShearMaximaAtTheDiagonals) {
  // a particle at (0.5, 0.5) in a low-shear patch whose γ̇ has four lobes at 45°, 135°, 225°, 315°
  // (−cos 4θ), in a unit square of γ̇ = 1 elsewhere; lattice spacing 0.005
  rundata::FieldSnapshot s;
  s.length = s.height = 1;
  s.n_cols = s.n_rows = 201;
  const double r = 0.025;
  for (int j = 0; j < s.n_rows; ++j)
    for (int i = 0; i < s.n_cols; ++i) {
      const double x = i * 0.005 - 0.5, y = j * 0.005 - 0.5, rho = std::hypot(x, y);
      const double th = std::atan2(y, x);
      s.shear_rate.push_back(rho < 5 * r ? 0.1 - 0.05 * std::cos(4 * th) : 1.0);
      s.phi.push_back(1.0);
      s.u.push_back(0);
      s.v.push_back(0);
    }
  s.particles.push_back({0, 1, 0.5, 0.5, r});
  rundata::RunInfo info;
  info.buffer_length = 0;
  const auto st = analysis::shear_stats(s, info);
  const auto m = analysis::shear_maxima_around_particles(s, info, st.p50);
  EXPECT_EQ(m.n_particles_used, 1);
  ASSERT_EQ(m.n_maxima, 4);
  EXPECT_NEAR(m.mean_distance_to_diagonal, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.fraction_within_15, 1.0);
  EXPECT_DOUBLE_EQ(m.angles[0], 45.0);
  // rotated by 45°: the maxima on the axes, as far from the diagonals as can be
  for (int j = 0; j < s.n_rows; ++j)
    for (int i = 0; i < s.n_cols; ++i) {
      const double x = i * 0.005 - 0.5, y = j * 0.005 - 0.5, rho = std::hypot(x, y);
      s.shear_rate[static_cast<std::size_t>(i + s.n_cols * j)] =
          rho < 5 * r ? 0.1 + 0.05 * std::cos(4 * std::atan2(y, x)) : 1.0;
    }
  const auto m2 = analysis::shear_maxima_around_particles(s, info, st.p50);
  ASSERT_EQ(m2.n_maxima, 4);
  EXPECT_NEAR(m2.mean_distance_to_diagonal, 45.0, 1e-9);
  EXPECT_DOUBLE_EQ(m2.fraction_within_15, 0.0);
  // not a low-shear region when the median is below the ring's mean: no particle used
  EXPECT_EQ(analysis::shear_maxima_around_particles(s, info, 0.05).n_particles_used, 0);
}

TEST(Analysis, CommandWritesJsonCsvAndFigures) {
  TempDir tmp;
  const rundata::RunData d = synthetic_run();
  {
    std::ofstream s(tmp.path() / "summary.json");
    s << R"({"case_name": "synthetic", "resolved_case": {"name": "synthetic", "domain": {"length": 10, "height": 1},
        "filling": {"inlet_velocity": 1, "buffer_length": 1}, "particles": {"radius": 0.025,
        "injection": {"interval": 1}}}})";
    std::ofstream p(tmp.path() / "particles.csv");
    p << "t,id,set,x,y,u,v,omega,theta,fx,fy,torque\n";
    for (const auto& r : d.particles)
      p << r.t << "," << r.id << "," << r.set << "," << r.x << "," << r.y << ",0,0,0,0,0,0,0\n";
    std::ofstream f(tmp.path() / "front.csv");
    f << "t,fluid_volume,front_x_center,front_x_wall\n";
    for (const auto& r : d.front)
      f << r.t << "," << r.fluid_volume << "," << r.front_x_center << "," << r.front_x_wall << "\n";
  }
  const std::string dir = tmp.path().string();
  ASSERT_EQ(app::analyze_command(dir, dir, analysis::Options{}), 0);
  std::ifstream in(tmp.path() / "analysis.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(j["analysis_time"].get<double>(), 4);
  EXPECT_NEAR(j["wall_order"]["rank_correlation"]["bottom"].get<double>(), -3 / std::sqrt(10.0), 1e-9);
  EXPECT_NEAR(j["newer_in_core"]["mean_rank_correlation"].get<double>(), -9 / std::sqrt(90.0), 1e-9);
  EXPECT_EQ(j["first_set_near_front"]["at"][0]["n_near_front"].get<int>(), 2);
  EXPECT_FALSE(j["first_set_near_front"]["at"][2]["reached"].get<bool>());  // t = 7 is past the run
  EXPECT_TRUE(j.contains("compare"));
  EXPECT_EQ(j["compare"]["wall_order"], j["wall_order"]);
  for (const char* f : {"analysis_near_front.png", "analysis_wall_order.png", "analysis_wall_arrivals.png"})
    EXPECT_GT(fs::file_size(tmp.path() / "figures" / f), 10000u) << f;
  // the arrivals file: a header and one line per event
  std::ifstream a(tmp.path() / "wall_arrivals.csv");
  int lines = 0;
  for (std::string l; std::getline(a, l);) ++lines;
  EXPECT_EQ(lines, 10);
  // --at a time with no output is refused, naming the output times
  analysis::Options at;
  at.at = 3.5;
  try {
    app::analyze_command(dir, std::nullopt, at);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--at 3.5"), std::string::npos) << e.what();
  }
}

// A committed run keeps particles.csv gzipped: read back the same rows, and a damaged copy named.
TEST(Analysis, ACompressedParticlesTableReadsAsThePlainOne) {
  TempDir tmp;
  const rundata::RunData d = synthetic_run();
  std::string text = "t,id,set,x,y,u,v,omega,theta,fx,fy,torque\n";
  for (const auto& r : d.particles)
    text += fmt::format("{},{},{},{:.17g},{:.17g},0,0,0,0,0,0,0\n", r.t, r.id, r.set, r.x, r.y);
  const std::string gz = (tmp.path() / "particles.csv.gz").string();
  {
    gzFile f = gzopen(gz.c_str(), "wb9");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
    ASSERT_EQ(gzclose(f), Z_OK);
  }
  ASSERT_LT(fs::file_size(gz), text.size());  // compressed, not stored
  const rundata::RunData back = rundata::load_run(tmp.path().string(), rundata::RunInfo{});
  ASSERT_EQ(back.particles.size(), d.particles.size());
  for (std::size_t k = 0; k < d.particles.size(); ++k) {
    EXPECT_EQ(back.particles[k].id, d.particles[k].id);
    EXPECT_EQ(back.particles[k].set, d.particles[k].set);
    EXPECT_EQ(back.particles[k].t, d.particles[k].t);
    EXPECT_EQ(back.particles[k].x, d.particles[k].x);
    EXPECT_EQ(back.particles[k].y, d.particles[k].y);
  }
  // a copy cut short is an error (zlib reads it as its beginning otherwise), naming the file
  {
    std::ifstream in(gz, std::ios::binary);
    const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(gz, std::ios::binary | std::ios::trunc) << whole.substr(0, whole.size() / 2);
  }
  try {
    rundata::load_run(tmp.path().string(), rundata::RunInfo{});
    FAIL() << "expected an error for a cut gzip file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cut short"), std::string::npos) << e.what();
  }
  // the plain table wins when both exist (with a warning); a damaged gzip file is an error naming it
  { std::ofstream(gz, std::ios::binary | std::ios::trunc) << "\x1f\x8b\x08 this is not deflate data"; }
  try {
    rundata::load_run(tmp.path().string(), rundata::RunInfo{});
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("particles.csv.gz"), std::string::npos) << e.what();
  }
  std::ofstream(tmp.path() / "particles.csv") << text;
  const rundata::RunData both = rundata::load_run(tmp.path().string(), rundata::RunInfo{});
  EXPECT_EQ(both.particles.size(), d.particles.size());
  ASSERT_EQ(both.warnings.size(), 1u);
  EXPECT_NE(both.warnings[0].find("both exist"), std::string::npos) << both.warnings[0];
}

TEST(Analysis, FreeParticleInSimpleShearHasItsMaximaAtTheDiagonals) {
  // The paper's reading of Figs. 7-8 ("like the suspended particle subject to the simple shear
  // flow"): a freely rotating disc (R = 0.1, 32 points) in the Couette flow of a periodic channel
  // (walls at ∓0.5), solved by the program; the four γ̇ maxima on r = 1.5R lie on ±45°, ±135°.
  TempDir tmp;
  {
    std::ofstream c(tmp.path() / "shear.yaml");
    c << "name: shear-one-particle\n"
         "domain: {length: 2, height: 1, periodic_x: true}\n"
         "mesh: {nx: 80, ny: 40}\n"
         "fluid: {model: newtonian, viscosity: 1}\n"
         "boundaries:\n"
         "  bottom: {type: velocity, value: [-0.5, 0]}\n"
         "  top: {type: velocity, value: [0.5, 0]}\n"
         "particles: {radius: 0.1, collocation_points: 32, list: [{x: 1, y: 0.5}]}\n"
         "time: {dt: 0.01, end: 0.01}\n"
         "output: {interval: 0.01, figures: true, fields: false}\n";  // figures: last_state.bin
  }
  const std::string out = (tmp.path() / "out").string();
  const std::string cmd = std::string(MOLDFILL_BINARY) + " run " + (tmp.path() / "shear.yaml").string() +
                          " -o " + out + " --threads 1 --quiet";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const rundata::RunData d = rundata::load_run(out);
  ASSERT_TRUE(d.last.has_value());
  const auto st = analysis::shear_stats(*d.last, d.info);
  EXPECT_NEAR(st.p50, 1.0, 0.05);  // the undisturbed shear rate U/H = 1 over most of the channel
  const auto m = analysis::shear_maxima_around_particles(*d.last, d.info, st.p50, false);
  ASSERT_EQ(m.n_particles_used, 1);
  ASSERT_EQ(m.n_maxima, 4);
  EXPECT_LE(m.mean_distance_to_diagonal, 5.0);  // the 72-point ring resolves 5°
  EXPECT_DOUBLE_EQ(m.fraction_within_15, 1.0);
}
