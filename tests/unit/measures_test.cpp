// The threshold-free measures (analysis/measures.h) and the per-step first wall contacts
// (particles/wall_contacts.h, wall_contacts.csv), on constructed inputs whose answers are worked
// out by hand in the comments, and on a short run whose particle is driven at a wall.
#include "analysis/measures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../common/process_util.h"
#include "../common/test_util.h"
#include "analysis/analysis.h"
#include "particles/wall_contacts.h"

namespace fs = std::filesystem;
using namespace moldfill;
using namespace moldfill::test;

namespace {

rundata::RunInfo channel_info() {
  rundata::RunInfo i;
  i.name = "constructed";
  i.length = 10;
  i.height = 1;
  i.filling = true;
  i.inlet_velocity = 1;
  i.buffer_length = 1;
  i.injection_interval = 1;
  i.particle_radius = 0.025;
  i.contact_fraction = 0.15;
  i.dt = 0.0025;
  return i;
}

rundata::WallContactRow contact(double t, int id, int set, const char* wall, const char* level, double x) {
  rundata::WallContactRow r;
  r.t = t, r.id = id, r.set = set, r.wall = wall, r.level = level, r.x = x;
  r.y = std::string(wall) == "bottom" ? 0.02 : 0.98;
  return r;
}

}  // namespace

TEST(Measures, ProbabilityDownstreamCountsTiesHalf) {
  // A = {1, 2, 3}, B = {2, 4}: pairs (1,2) 0, (1,4) 0, (2,2) ½, (2,4) 0, (3,2) 1, (3,4) 0 → 1.5 / 6
  EXPECT_DOUBLE_EQ(analysis::prob_greater({1, 2, 3}, {2, 4}), 0.25);
  EXPECT_DOUBLE_EQ(analysis::prob_greater({2, 4}, {1, 2, 3}), 0.75);
  EXPECT_DOUBLE_EQ(analysis::prob_greater({5}, {5}), 0.5);
  EXPECT_TRUE(std::isnan(analysis::prob_greater({}, {1})));
}

TEST(Measures, ChanceLevelOfTheSamplingUsed) {
  // every 5°: of the 18 angles 0, 5, …, 85 those within 15° of 45° are 30 … 60: 7 → 38.9 %
  EXPECT_DOUBLE_EQ(analysis::chance_within_of_diagonal(5, 15), 7.0 / 18);
  // every 10°: 0 … 80, distances 45 35 25 15 5 5 15 25 35: four within 15°
  EXPECT_DOUBLE_EQ(analysis::chance_within_of_diagonal(10, 15), 4.0 / 9);
  // a continuous angle: 15 / 45
  EXPECT_DOUBLE_EQ(analysis::chance_within_of_diagonal(0, 15), 1.0 / 3);
  // mean distance: (45 + 2 (5 + 10 + … + 40)) / 18 = 405 / 18
  EXPECT_DOUBLE_EQ(analysis::chance_mean_distance_to_diagonal(5), 22.5);
  // every 30°: 0, 30, 60 → distances 45, 15, 15
  EXPECT_DOUBLE_EQ(analysis::chance_mean_distance_to_diagonal(30), 25.0);
}

TEST(Measures, FourthModePhaseWithALinearBackground) {
  // g = cos 4(θ − θ0) + 0.7 + 0.5 cos θ − 0.2 sin θ (a uniform gradient across the particle)
  for (const double theta0 : {0.0, 30.0, 45.0, 80.0}) {
    std::vector<double> g(72);
    for (int k = 0; k < 72; ++k) {
      const double th = 2 * M_PI * k / 72;
      g[k] = 2.5 * std::cos(4 * (th - theta0 * M_PI / 180)) + 0.7 + 0.5 * std::cos(th) - 0.2 * std::sin(th);
    }
    const auto m = analysis::fourth_mode(g);
    EXPECT_NEAR(m.phase_deg, theta0, 1e-9) << theta0;
    EXPECT_NEAR(m.amplitude, 2.5, 1e-12) << theta0;
  }
}

TEST(Measures, RingPhaseOverParticles) {
  auto ring = [](double theta0) {
    std::vector<double> g(72);
    for (int k = 0; k < 72; ++k) {
      const double th = 2 * M_PI * k / 72;
      g[k] = 2 + std::cos(4 * (th - theta0 * M_PI / 180)) + 0.3 * std::sin(th);
    }
    return g;
  };
  // θ0 = 40 and 50 on two rings: distances 5, 5; 4θ0 = 160°, 200° → resultant |cos 20°|
  const auto p = analysis::ring_phase({ring(40), ring(50)});
  EXPECT_EQ(p.n_particles, 2);
  EXPECT_NEAR(p.mean_distance_to_diagonal, 5, 1e-9);
  EXPECT_DOUBLE_EQ(p.fraction_within_15, 1.0);
  EXPECT_NEAR(p.mean_mode_phase, 45, 1e-9);
  EXPECT_NEAR(p.resultant_length, std::cos(20 * M_PI / 180), 1e-12);
  EXPECT_NEAR(p.mean_relative_amplitude, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(p.chance_fraction_within_15, 1.0 / 3);
  // four phases a quarter period apart (4θ0 = 0, 90, 180, 270°): no common phase, Rayleigh p = 1
  const auto u = analysis::ring_phase({ring(0), ring(22.5), ring(45), ring(67.5)});
  EXPECT_NEAR(u.resultant_length, 0, 1e-12);
  EXPECT_NEAR(u.rayleigh_p, 1, 1e-9);
  EXPECT_NEAR(u.mean_distance_to_diagonal, (45 + 22.5 + 0 + 22.5) / 4, 1e-9);
  EXPECT_DOUBLE_EQ(u.fraction_within_15, 0.25);
}

TEST(Measures, FirstContactsOverlapAndArrivalsFromThePerStepFile) {
  rundata::RunData d;
  d.info = channel_info();
  // set 1 (injected at t = 0): ids 0, 1, 2; set 2 (t = 1): ids 3, 4; set 3 (t = 2): id 5
  for (const double t : {0.0, 1.0, 2.0, 3.0})
    for (int id = 0; id < 6; ++id) {
      const int set = id < 3 ? 1 : (id < 5 ? 2 : 3);
      if (set - 1 <= t) d.particles.push_back({t, id, set, 2.0 + id, 0.5});
    }
  d.wall_contacts = std::vector<rundata::WallContactRow>{
      contact(1.2025, 0, 1, "bottom", "near", 4.1),  // id 0: near at 1.2025, x 4.1 ...
      contact(1.5, 0, 1, "bottom", "contact", 4.4),  // ... contact at 1.5, x 4.4
      contact(1.4, 1, 1, "top", "near", 5.0),        // id 1: near the top at 1.4 ...
      contact(1.3, 1, 1, "bottom", "near", 4.9),     // ... and the bottom before: 1.3, x 4.9
      contact(1.0, 3, 2, "bottom", "near", 0.6),     // id 3: near at its injection: left out
      contact(2.5, 3, 2, "bottom", "contact", 3.0),  //   (its later contact too)
      contact(2.0, 4, 2, "top", "near", 0.9),        // id 4: near in the buffer zone (x < d) ...
      contact(2.2, 4, 2, "top", "near", 4.0),        // (a second row of one event: the earliest counts)
      contact(2.75, 5, 3, "bottom", "near", 6.0),    // id 5
      contact(3.5, 2, 1, "bottom", "near", 9.0),     // id 2: after the analysis time t = 3
  };
  const auto m = analysis::threshold_free_measures(d, 3.0);
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_DOUBLE_EQ(m.contacts_resolution, 0.0025);
  ASSERT_EQ(m.first_contacts.size(), 2u);
  const auto& near = m.first_contacts[1];
  ASSERT_EQ(near.level, "near");
  // near, past the buffer: id 0 (1.2025, x 4.1), id 1 (1.3, x 4.9), id 4 (2.2, x 4.0), id 5 (2.75, x 6)
  ASSERT_EQ(near.events.size(), 4u);
  EXPECT_EQ(near.events[0].id, 0);
  EXPECT_EQ(near.events[1].wall, "bottom");
  ASSERT_EQ(near.per_set.size(), 3u);
  EXPECT_EQ(near.per_set[0].n_particles, 3);
  EXPECT_EQ(near.per_set[0].n_events, 2);
  EXPECT_DOUBLE_EQ(near.per_set[0].x_median, 4.5);
  EXPECT_DOUBLE_EQ(near.per_set[0].t_median, 1.25125);  // (1.2025 + 1.3) / 2, set 1 injected at 0
  EXPECT_EQ(near.per_set[1].n_events, 1);
  EXPECT_EQ(near.per_set[1].n_left_out_started_near_wall, 1);
  EXPECT_DOUBLE_EQ(near.per_set[1].t_min, 1.2);    // 2.2 − 1
  EXPECT_DOUBLE_EQ(near.per_set[2].t_mean, 0.75);  // 2.75 − 2
  const auto& con = m.first_contacts[0];
  ASSERT_EQ(con.events.size(), 1u);  // id 0 only (id 3 left out)
  EXPECT_DOUBLE_EQ(con.gap_over_radius, 0.15);
  // overlap of the first-contact (near) x: set 1 {4.1, 4.9} vs set 2 {4.0}: both downstream → 1;
  // set 2 {4.0} vs set 3 {6.0}: 0; mean 0.5
  const auto* ov = &m.deposit_overlap[0];
  for (const auto& o : m.deposit_overlap)
    if (o.deposits == "first_contact_near") ov = &o;
  ASSERT_EQ(ov->deposits, "first_contact_near");
  ASSERT_EQ(ov->pairs.size(), 2u);
  EXPECT_DOUBLE_EQ(ov->pairs[0].p_downstream, 1.0);
  EXPECT_DOUBLE_EQ(ov->pairs[1].p_downstream, 0.0);
  EXPECT_DOUBLE_EQ(ov->mean_p_downstream, 0.5);
  // cumulative near arrivals at the output times 0, 1, 2, 3: set 1 0 0 2 2, set 2 0 0 0 1, set 3 0 0 0 1
  const auto& ca = m.cumulative_arrivals[1];
  ASSERT_EQ(ca.t.size(), 4u);
  EXPECT_EQ(ca.n_by_set[0], (std::vector<int>{0, 0, 2, 2}));
  EXPECT_EQ(ca.n_total, (std::vector<int>{0, 0, 2, 4}));
}

TEST(Measures, FallBackToTheOutputTimesWithAWarning) {
  rundata::RunData d;
  d.info = channel_info();  // c = 0.15: contact below a gap of 0.00375 (y < 0.02875)
  // id 0 (set 1): y 0.5 → 0.045 (gap 0.02 ≤ R: near at t = 1) → 0.027 (gap 0.002: contact at t = 2)
  d.particles = {{0, 0, 1, 1.5, 0.5}, {1, 0, 1, 3, 0.045}, {2, 0, 1, 5, 0.027}};
  const auto m = analysis::threshold_free_measures(d, 2.0);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("no wall_contacts.csv"), std::string::npos) << m.warnings[0];
  EXPECT_DOUBLE_EQ(m.contacts_resolution, 1.0);
  ASSERT_EQ(m.first_contacts[1].events.size(), 1u);
  EXPECT_DOUBLE_EQ(m.first_contacts[1].events[0].t, 1);
  EXPECT_DOUBLE_EQ(m.first_contacts[1].events[0].x, 3);
  ASSERT_EQ(m.first_contacts[0].events.size(), 1u);
  EXPECT_DOUBLE_EQ(m.first_contacts[0].events[0].t, 2);
}

TEST(Measures, NearFrontInTheCore) {
  rundata::RunData d;
  d.info = channel_info();
  // front at x = 7: set-1 particles at x 6.5 (y 0.5: core), 6.2 (y 0.2: near, not core), 7.5
  // (y 0.74: core), 5.5 (not near); a set-2 particle in the core near the front (not counted)
  d.particles = {{3, 0, 1, 6.5, 0.5},
                 {3, 1, 1, 6.2, 0.2},
                 {3, 2, 1, 7.5, 0.74},
                 {3, 3, 1, 5.5, 0.5},
                 {3, 4, 2, 6.9, 0.5}};
  d.front = {{3, 4, 7.0, 6.0}};
  const auto nf = analysis::first_set_near_front(d);
  ASSERT_EQ(nf.size(), 1u);
  EXPECT_EQ(nf[0].n_near, 3);
  EXPECT_EQ(nf[0].n_near_core, 2);
  EXPECT_DOUBLE_EQ(nf[0].fraction_core, 0.5);
}

TEST(Measures, PairedDisplacementPairsBySetAndSlotNotById) {
  rundata::RunData a, b;
  a.info = b.info = channel_info();
  // slots (first rows) alike for ids 0, 1; id 2 starts elsewhere in b (another slot: both unpaired);
  // a's id 3 and b's id 5 share a slot (an injection skipped in b shifted the id): paired; set 2 at
  // t = 1 reuses set 1's places (same_pattern): a's id 4 and b's id 6 pair with each other, not with
  // id 0; a's id 7 (set 2) first appears at t = 0.5, not at its injection time 1
  a.particles = {{0, 0, 1, 0.5, 0.5},   {0, 1, 1, 0.5, 0.2}, {0, 2, 1, 0.7, 0.7}, {0, 3, 1, 0.8, 0.4},
                 {0.5, 7, 2, 0.9, 0.9}, {1, 4, 2, 0.5, 0.5}, {4, 0, 1, 5.0, 0.5}, {4, 1, 1, 4.0, 0.1},
                 {4, 2, 1, 3.0, 0.7},   {4, 3, 1, 3.0, 0.4}, {4, 4, 2, 2.0, 0.5}};
  b.particles = {{0, 0, 1, 0.5, 0.5},  {0, 1, 1, 0.5, 0.2}, {0, 2, 1, 0.6, 0.7}, {0, 5, 1, 0.8, 0.4},
                 {1, 6, 2, 0.5, 0.5},  {4, 0, 1, 4.0, 0.5}, {4, 1, 1, 4.5, 0.2}, {4, 2, 1, 3.0, 0.7},
                 {4, 5, 1, 2.5, 0.45}, {4, 6, 2, 1.5, 0.5}};
  const auto p = analysis::paired_displacement(a, b, 4);
  EXPECT_EQ(p.n_paired, 4);
  EXPECT_EQ(p.n_id_shifted, 2);
  EXPECT_EQ(p.n_only_one_run, 2);
  EXPECT_EQ(p.n_first_row_not_at_injection, 1);
  // dx: +1, −0.5, +0.5, +0.5; dy: 0, −0.1, −0.05, 0; |y − ½| here minus there: 0, 0.1, 0.05, 0
  EXPECT_NEAR(p.dx_mean, 0.375, 1e-12);
  EXPECT_NEAR(p.dy_mean, -0.0375, 1e-12);
  EXPECT_NEAR(p.distance_mean, (1 + std::sqrt(0.26) + std::sqrt(0.2525) + 0.5) / 4, 1e-12);
  EXPECT_NEAR(p.d_centre_distance_mean, 0.0375, 1e-12);
  ASSERT_EQ(p.per_set.size(), 2u);
  EXPECT_EQ(p.per_set[0].n, 3);
  EXPECT_EQ(p.per_set[1].n, 1);
  EXPECT_NEAR(p.per_set[1].dx_mean, 0.5, 1e-12);
}

TEST(WallContacts, DetectorReportsEachParticleWallAndLevelOnce) {
  particles::ParticleSet p;
  p.add(7, 2, 3.0, 0.06, 0.05, 8);  // gap 0.01 to the bottom: contact (< 0.5 R = 0.025) and near
  p.add(8, 2, 4.0, 0.93, 0.05, 8);  // gap 0.02 to the top: contact and near
  p.add(9, 3, 5.0, 0.5, 0.05, 8);   // far from both
  p.add(10, 3, 6.0, 0.1, 0.05, 8);  // gap 0.05 = R: near (≤ R), not contact
  particles::FirstWallContacts d(0.5);
  const auto e = d.update(p, 1.0);
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e[0].id, 7);
  EXPECT_EQ(e[0].level, particles::ContactLevel::contact);
  EXPECT_NEAR(e[0].gap, 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(e[0].threshold, 0.025);
  EXPECT_EQ(e[2].wall, particles::Wall::top);
  EXPECT_EQ(e[4].id, 10);
  EXPECT_EQ(e[4].level, particles::ContactLevel::near);
  // the same configuration again: nothing new; a mark from a restart suppresses an event
  EXPECT_TRUE(d.update(p, 1.0).empty());
  particles::FirstWallContacts r(0.5);
  r.mark(7, particles::Wall::bottom, particles::ContactLevel::contact);
  EXPECT_EQ(r.update(p, 1.0).size(), 4u);
}

TEST(WallContacts, RunDetectsTheContactAtTheStepNotAtTheOutputTime) {
  // a prescribed disk (R = 0.05) driven down at v = −1 from y = 0.503: gap 0.453 − t to the bottom;
  // near (gap ≤ R = 0.05) from t = 0.403, first step 0.41; contact (gap < 0.5 R, no lubrication)
  // from t = 0.428, first step 0.43; the outputs every 0.11 would say 0.44 for both
  TempDir tmp;
  {
    std::ofstream c(tmp.path() / "down.yaml");
    c << "name: down\n"
         "domain: {length: 2, height: 1, periodic_x: true}\n"
         "mesh: {nx: 40, ny: 20}\n"
         "fluid: {model: newtonian, viscosity: 1}\n"
         "boundaries:\n"
         "  bottom: {type: no_slip}\n"
         "  top: {type: velocity, value: [1, 0]}\n"
         "particles: {radius: 0.05, list: [{x: 1, y: 0.503, motion: prescribed, velocity: [0, -1]}]}\n"
         "time: {dt: 0.01, end: 0.44}\n"
         "output: {interval: 0.11, figures: false, fields: false}\n";
  }
  const fs::path out = tmp.path() / "out";
  ASSERT_EQ(run_moldfill_logged(
                {"run", (tmp.path() / "down.yaml").string(), "-o", out.string(), "--quiet", "--threads", "1"},
                tmp.path() / "run.log"),
            0)
      << read_text(tmp.path() / "run.log");
  const auto lines = read_lines(out / "wall_contacts.csv");
  ASSERT_EQ(lines.size(), 3u) << read_text(out / "wall_contacts.csv");
  EXPECT_EQ(lines[0], "t,step,id,set,wall,level,threshold,x,y,gap");
  EXPECT_EQ(lines[1].substr(0, 26), "0.41,41,0,0,bottom,near,0.") << lines[1];
  EXPECT_EQ(lines[2].substr(0, 30), "0.43,43,0,0,bottom,contact,0.0") << lines[2];
  const auto d = rundata::load_run(out.string());
  ASSERT_TRUE(d.wall_contacts.has_value());
  ASSERT_EQ(d.wall_contacts->size(), 2u);
  EXPECT_NEAR((*d.wall_contacts)[1].gap, 0.023, 1e-9);  // y = 0.503 − 0.43, minus R
  // without the file (a run of an older version) the analysis falls back to the output times
  const auto m = analysis::threshold_free_measures(d, 0.44);
  ASSERT_EQ(m.first_contacts[1].events.size(), 1u);
  EXPECT_NEAR(m.first_contacts[1].events[0].t, 0.41, 1e-12);
  fs::remove(out / "wall_contacts.csv");
  const auto old = analysis::threshold_free_measures(rundata::load_run(out.string()), 0.44);
  ASSERT_EQ(old.warnings.size(), 1u);
  ASSERT_EQ(old.first_contacts[1].events.size(), 1u);
  EXPECT_NEAR(old.first_contacts[1].events[0].t, 0.44, 1e-12);
}
