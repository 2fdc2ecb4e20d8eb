// io/case_file: parsing, defaults, --set overrides, implied boundaries, dump -> parse round trip.
#include "io/case_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

using moldfill::io::dump_case;
using moldfill::io::parse_case;
using moldfill::sim::BcType;
using moldfill::sim::Case;
using moldfill::sim::SideBc;

namespace {

const char* kMinimal = R"(
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 2}
)";

// Every key of the case file (README.md "Writing a case") (boundaries and filling in two cases: together they
// are an error).
const char* kAllKeys = R"(
name: all-keys
domain: {length: 10, height: 1, periodic_x: false}
mesh: {nx: 400, ny: 40, wall_cell: 0.0125}
fluid: {model: carreau-yasuda, eta0: 1, eta_inf: 0.2, lambda: 1.6, n: 0.2, a: 1.25}
air: {viscosity: 1.0e-3}
body_force: [0.5, -0.25]
filling:
  inlet_velocity: 1
  buffer_length: 1
  initial_fill_length: 1.5
  dry_walls: free_slip
particles:
  radius: 0.025
  collocation_points: 16
  collocation_retraction: 0.0625
  injection: {per_set: 50, interval: 1, until: 8, seed: 7, same_pattern: false, min_gap: 0.005, on_overlap: error}
  random: {count: 45, region: [1, 9], seed: 3, min_gap: 0.005}
  repulsion: {enabled: true, range: 0.01, strength: 2.5}
  lubrication: {enabled: true, cutoff: 0.75}
  list:
    - {x: 5, y: 0.5, radius: 0.1, motion: free}
    - {x: 2, y: 0.5, motion: prescribed, velocity: [1, 0], omega: 0.3}
time: {dt: 0.0025, end: 8}
solver: {linear: umfpack, picard_tol: 1.0e-7, picard_max_iter: 30, reuse: none, phi_limiter: false}
output:
  interval: 0.5
  fields: false
  figures: true
  checkpoint_interval: 1
  probes: [[5, 0.5], [5, 0.25]]
  lines: [{from: [5, 0], to: [5, 1], n: 41}]
)";

const char* kSegments = R"(
name: segments
domain: {length: 3, height: 1}
mesh: {nx: 30, ny: 10}
fluid: {model: cross, eta0: 2, eta_inf: 0.1, lambda: 0.5, n: 0.4}
boundaries:
  bottom: [{to: 1, type: velocity, value: [1, 0]}, {from: 1, to: 2.5, type: wetting}, {type: no_slip}]
  top: {type: velocity, value: [1, 0]}
  left: {type: velocity, value: [0.5, 0]}
  right: {type: traction_free}
)";

std::vector<double> fluid_params(const moldfill::rheology::FluidModel& f) {
  namespace r = moldfill::rheology;
  if (const auto* m = std::get_if<r::Newtonian>(&f)) return {0, m->viscosity};
  if (const auto* m = std::get_if<r::CarreauYasuda>(&f))
    return {1, m->eta0, m->eta_inf, m->lambda, m->n, m->a};
  if (const auto* m = std::get_if<r::Cross>(&f)) return {2, m->eta0, m->eta_inf, m->lambda, m->n};
  const auto& m = std::get<r::PowerLaw>(f);
  return {3, m.k, m.n, m.shear_rate_min};
}

void expect_side_eq(const SideBc& a, const SideBc& b, const char* side) {
  SCOPED_TRACE(side);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].from, b.segments[i].from);
    EXPECT_EQ(a.segments[i].to, b.segments[i].to);
    EXPECT_EQ(a.segments[i].type, b.segments[i].type);
    EXPECT_EQ(a.segments[i].value, b.segments[i].value);
  }
}

/// Field-by-field equality of two cases.
void expect_case_eq(const Case& a, const Case& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.periodic_x, b.periodic_x);
  EXPECT_EQ(a.nx, b.nx);
  EXPECT_EQ(a.ny, b.ny);
  EXPECT_EQ(a.wall_cell, b.wall_cell);
  EXPECT_EQ(fluid_params(a.fluid), fluid_params(b.fluid));
  EXPECT_EQ(a.air_viscosity, b.air_viscosity);
  EXPECT_EQ(a.body_force, b.body_force);
  ASSERT_EQ(a.filling.has_value(), b.filling.has_value());
  if (a.filling) {
    EXPECT_EQ(a.filling->inlet_velocity, b.filling->inlet_velocity);
    EXPECT_EQ(a.filling->buffer_length, b.filling->buffer_length);
    EXPECT_EQ(a.filling->initial_fill_length, b.filling->initial_fill_length);
    EXPECT_EQ(a.filling->dry_walls, b.filling->dry_walls);
  }
  EXPECT_EQ(a.boundaries.given, b.boundaries.given);
  expect_side_eq(a.boundaries.bottom, b.boundaries.bottom, "bottom");
  expect_side_eq(a.boundaries.top, b.boundaries.top, "top");
  expect_side_eq(a.boundaries.left, b.boundaries.left, "left");
  expect_side_eq(a.boundaries.right, b.boundaries.right, "right");
  const auto &p = a.particles, &q = b.particles;
  EXPECT_EQ(p.given, q.given);
  EXPECT_EQ(p.radius, q.radius);
  EXPECT_EQ(p.collocation_points, q.collocation_points);
  EXPECT_EQ(p.collocation_retraction, q.collocation_retraction);
  ASSERT_EQ(p.injection.has_value(), q.injection.has_value());
  if (p.injection) {
    EXPECT_EQ(p.injection->per_set, q.injection->per_set);
    EXPECT_EQ(p.injection->interval, q.injection->interval);
    EXPECT_EQ(p.injection->until, q.injection->until);
    EXPECT_EQ(p.injection->seed, q.injection->seed);
    EXPECT_EQ(p.injection->same_pattern, q.injection->same_pattern);
    EXPECT_EQ(p.injection->min_gap, q.injection->min_gap);
    EXPECT_EQ(p.injection->on_overlap_error, q.injection->on_overlap_error);
  }
  ASSERT_EQ(p.random.has_value(), q.random.has_value());
  if (p.random) {
    EXPECT_EQ(p.random->count, q.random->count);
    EXPECT_EQ(p.random->region, q.random->region);
    EXPECT_EQ(p.random->seed, q.random->seed);
    EXPECT_EQ(p.random->min_gap, q.random->min_gap);
  }
  EXPECT_EQ(p.repulsion.enabled, q.repulsion.enabled);
  EXPECT_EQ(p.repulsion.range, q.repulsion.range);
  EXPECT_EQ(p.repulsion.strength, q.repulsion.strength);
  EXPECT_EQ(p.lubrication.enabled, q.lubrication.enabled);
  EXPECT_EQ(p.lubrication.cutoff, q.lubrication.cutoff);
  ASSERT_EQ(p.list.size(), q.list.size());
  for (std::size_t i = 0; i < p.list.size(); ++i) {
    EXPECT_EQ(p.list[i].x, q.list[i].x);
    EXPECT_EQ(p.list[i].y, q.list[i].y);
    EXPECT_EQ(p.list[i].radius, q.list[i].radius);
    EXPECT_EQ(p.list[i].motion, q.list[i].motion);
    EXPECT_EQ(p.list[i].velocity, q.list[i].velocity);
    EXPECT_EQ(p.list[i].omega, q.list[i].omega);
  }
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.end, b.time.end);
  EXPECT_EQ(a.solver.linear, b.solver.linear);
  EXPECT_EQ(a.solver.picard_tol, b.solver.picard_tol);
  EXPECT_EQ(a.solver.picard_max_iter, b.solver.picard_max_iter);
  EXPECT_EQ(a.solver.reuse, b.solver.reuse);
  EXPECT_EQ(a.solver.phi_limiter, b.solver.phi_limiter);
  EXPECT_EQ(a.output.interval, b.output.interval);
  EXPECT_EQ(a.output.fields, b.output.fields);
  EXPECT_EQ(a.output.figures, b.output.figures);
  EXPECT_EQ(a.output.checkpoint_interval, b.output.checkpoint_interval);
  EXPECT_EQ(a.output.probes, b.output.probes);
  ASSERT_EQ(a.output.lines.size(), b.output.lines.size());
  for (std::size_t i = 0; i < a.output.lines.size(); ++i) {
    EXPECT_EQ(a.output.lines[i].from, b.output.lines[i].from);
    EXPECT_EQ(a.output.lines[i].to, b.output.lines[i].to);
    EXPECT_EQ(a.output.lines[i].n, b.output.lines[i].n);
  }
}

void expect_round_trip(const Case& c) {
  const std::string yaml = dump_case(c);
  SCOPED_TRACE(yaml);
  const Case again = parse_case(yaml, "dump");
  expect_case_eq(c, again);
  EXPECT_EQ(dump_case(again), yaml);
}

std::string error_of(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    parse_case(yaml, "x.yaml", sets);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(CaseFile, RoundTripAllKeys) {
  const Case c = parse_case(kAllKeys, "all.yaml");
  EXPECT_EQ(c.name, "all-keys");
  EXPECT_EQ(c.particles.list.size(), 2u);
  EXPECT_EQ(c.particles.list[1].motion, moldfill::sim::Motion::prescribed);
  EXPECT_EQ(c.particles.list[1].omega, 0.3);
  EXPECT_TRUE(c.particles.injection->on_overlap_error);
  EXPECT_EQ(c.solver.linear, moldfill::sim::LinearSolverKind::umfpack);
  EXPECT_FALSE(c.solver.reuse);
  EXPECT_FALSE(c.solver.phi_limiter);
  EXPECT_EQ(c.filling->dry_walls, moldfill::sim::DryWalls::free_slip);
  EXPECT_EQ(c.wall_cell, 0.0125);
  // the graded rows' ratio and range as a comment after mesh:
  EXPECT_NE(dump_case(c).find("mesh: {nx: 400, ny: 40, wall_cell: 0.0125}\n# graded rows: ratio "),
            std::string::npos)
      << dump_case(c);
  EXPECT_EQ(dump_case(parse_case(kMinimal, "minimal.yaml")).find("graded"), std::string::npos);
  expect_round_trip(c);
}

TEST(CaseFile, RoundTripSegmentsAndEveryBuiltinCase) {
  const Case s = parse_case(kSegments, "segments.yaml");
  ASSERT_EQ(s.boundaries.bottom.segments.size(), 3u);
  EXPECT_EQ(s.boundaries.bottom.segments[1].from, 1);
  EXPECT_EQ(s.boundaries.bottom.segments[1].to, 2.5);
  EXPECT_EQ(s.boundaries.bottom.segments[2].from, 2.5);
  EXPECT_EQ(s.boundaries.bottom.segments[2].to, 3);
  EXPECT_TRUE(s.boundaries.given);
  expect_round_trip(s);
  expect_round_trip(parse_case(kMinimal, "minimal.yaml"));
  for (const auto& b : moldfill::io::builtin_cases()) {
    SCOPED_TRACE(b.name);
    expect_round_trip(moldfill::io::load_case(b.name));
  }
}

TEST(CaseFile, Defaults) {
  const Case c = parse_case(kMinimal, "dir/minimal.yaml");
  EXPECT_EQ(c.name, "minimal");  // the file's stem
  EXPECT_FALSE(c.periodic_x);
  EXPECT_EQ(std::get<moldfill::rheology::Newtonian>(c.fluid).viscosity, 2);
  EXPECT_EQ(c.air_viscosity, 1e-3);
  EXPECT_EQ(c.body_force, (std::array<double, 2>{0, 0}));
  EXPECT_FALSE(c.filling);
  EXPECT_FALSE(c.particles.given);
  EXPECT_EQ(c.time.end, 0);
  EXPECT_EQ(c.solver.linear, moldfill::sim::LinearSolverKind::automatic);
  EXPECT_EQ(c.solver.picard_tol, 1e-6);
  EXPECT_EQ(c.solver.picard_max_iter, 50);
  EXPECT_TRUE(c.solver.reuse);
  EXPECT_TRUE(c.solver.phi_limiter);  // bounded φ by default
  EXPECT_FALSE(c.output.interval);
  EXPECT_FALSE(c.output.checkpoint_interval);
  EXPECT_TRUE(c.output.fields);
  // neither filling nor boundaries: all sides no_slip, as concrete whole-side segments
  EXPECT_FALSE(c.boundaries.given);
  for (const SideBc* s : {&c.boundaries.bottom, &c.boundaries.top}) {
    ASSERT_EQ(s->segments.size(), 1u);
    EXPECT_EQ(s->segments[0].type, BcType::no_slip);
    EXPECT_EQ(s->segments[0].from, 0);
    EXPECT_EQ(s->segments[0].to, 4);
  }
  ASSERT_EQ(c.boundaries.left.segments.size(), 1u);
  EXPECT_EQ(c.boundaries.left.segments[0].to, 1);
  // a boundaries section with sides left out: those are no_slip
  const Case d = parse_case(std::string(kMinimal) + "boundaries: {right: {type: traction_free}}\n", "d.yaml");
  EXPECT_TRUE(d.boundaries.given);
  EXPECT_EQ(d.boundaries.bottom.segments[0].type, BcType::no_slip);
  EXPECT_EQ(d.boundaries.right.segments[0].type, BcType::traction_free);
  // defaults of optional sub-keys
  const Case p = parse_case(
      std::string(kMinimal) +
          "filling: {}\ntime: {dt: 0.01, end: 2}\nparticles: {injection: {per_set: 3, interval: 0.5}}\n",
      "p.yaml");
  EXPECT_EQ(p.filling->inlet_velocity, 1);
  EXPECT_EQ(p.filling->fill_length(), 1);
  EXPECT_EQ(p.particles.radius, 0.025);
  EXPECT_FALSE(p.particles.collocation_points);
  EXPECT_FALSE(p.particles.collocation_retraction);  // the measured default
  EXPECT_EQ(p.particles.injection->until, 2);        // the end time
  EXPECT_EQ(p.particles.injection->seed, 1u);
  EXPECT_TRUE(p.particles.injection->same_pattern);
  EXPECT_FALSE(p.particles.injection->on_overlap_error);
}

TEST(CaseFile, ImpliedFillingBoundaries) {
  const Case c =
      parse_case(std::string(kMinimal) + "filling: {inlet_velocity: 2, buffer_length: 0.5}\n", "f.yaml");
  const auto& b = c.boundaries;
  EXPECT_FALSE(b.given);
  ASSERT_EQ(b.left.segments.size(), 1u);
  EXPECT_EQ(b.left.segments[0].type, BcType::velocity);
  EXPECT_EQ(b.left.segments[0].value, (std::array<double, 2>{2, 0}));
  ASSERT_EQ(b.right.segments.size(), 1u);
  EXPECT_EQ(b.right.segments[0].type, BcType::traction_free);
  for (const SideBc* s : {&b.bottom, &b.top}) {
    ASSERT_EQ(s->segments.size(), 2u);
    EXPECT_EQ(s->segments[0].type, BcType::velocity);
    EXPECT_EQ(s->segments[0].value, (std::array<double, 2>{2, 0}));
    EXPECT_EQ(s->segments[0].from, 0);
    EXPECT_EQ(s->segments[0].to, 0.5);
    EXPECT_EQ(s->segments[1].type, BcType::wetting);
    EXPECT_EQ(s->segments[1].from, 0.5);
    EXPECT_EQ(s->segments[1].to, 4);
  }
  EXPECT_EQ(c.filling->fill_length(), 0.5);
}

TEST(CaseFile, SetOverrides) {
  const Case c = parse_case(kMinimal, "m.yaml",
                            {"mesh.nx=200", "body_force=[1,0]", "time.end=2", "time.dt=0.5", "name=other",
                             "output.lines=[{from: [1, 0], to: [1, 1], n: 5}]", "output.lines.0.n=9"});
  EXPECT_EQ(c.nx, 200);
  EXPECT_EQ(c.body_force, (std::array<double, 2>{1, 0}));
  EXPECT_EQ(c.time.end, 2);
  EXPECT_EQ(c.name, "other");
  ASSERT_EQ(c.output.lines.size(), 1u);
  EXPECT_EQ(c.output.lines[0].n, 9);
  EXPECT_EQ(parse_case(kMinimal, "m.yaml",
                       {"output.lines=[{from: [1, 0], to: [1, 1], n: 5}]", "output.lines[0].n=7"})
                .output.lines[0]
                .n,
            7);
  // a new section is created on the way
  EXPECT_EQ(parse_case(kMinimal, "m.yaml", {"solver.linear=mumps"}).solver.linear,
            moldfill::sim::LinearSolverKind::mumps);
  // switching the fluid model drops the old model's keys
  const Case cy = parse_case(
      kMinimal, "m.yaml",
      {"fluid.model=carreau-yasuda", "fluid.eta0=1", "fluid.lambda=1.6", "fluid.n=0.2", "fluid.a=2"});
  ASSERT_TRUE(std::holds_alternative<moldfill::rheology::CarreauYasuda>(cy.fluid));
  EXPECT_EQ(std::get<moldfill::rheology::CarreauYasuda>(cy.fluid).lambda, 1.6);
  // a whole mapping replaced
  EXPECT_TRUE(std::holds_alternative<moldfill::rheology::PowerLaw>(
      parse_case(kMinimal, "m.yaml", {"fluid={model: power-law, k: 1, n: 0.5}"}).fluid));
  // null removes the key: the default applies again
  const std::string with_air = std::string(kMinimal) + "air: {viscosity: 0.5}\n";
  EXPECT_EQ(parse_case(with_air, "m.yaml", {"air=null"}).air_viscosity, 1e-3);
  // an empty value is refused (a forgotten value must not silently remove a key), saying how to
  // give an empty list or remove the key
  const std::string empty = error_of(with_air, {"air="});
  EXPECT_NE(empty.find("x.yaml: air: --set needs a value"), std::string::npos) << empty;
  EXPECT_NE(empty.find("[] for an empty list"), std::string::npos) << empty;
  EXPECT_NE(empty.find("air=null"), std::string::npos) << empty;
  EXPECT_NE(error_of(kMinimal, {"output.probes=  "}).find("--set needs a value"), std::string::npos);
  // errors: unknown keys, bad values, bad paths; they name the --set
  EXPECT_NE(
      error_of(kMinimal, {"mesh.nz=3"}).find("x.yaml: mesh.nz: unknown key; allowed keys of mesh: nx, ny"),
      std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"mesh.nz=3"}).find("(from --set mesh.nz=3)"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"bogus=1"}).find("bogus: unknown key; allowed top-level keys"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"mesh.nx=-3"}).find("x.yaml: mesh.nx: must be an integer >= 1, got -3"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"mesh.nx.deep=1"}).find("not a mapping"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"mesh.nx"}).find("expected key.path=value"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"body_force=[1,"}).find("not valid YAML"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"fluid.model=cross"}).find("fluid.eta0: required for model cross"),
            std::string::npos);
}

TEST(CaseFile, ErrorMessages) {
  EXPECT_EQ(
      error_of(
          "domain: {length: 4, height: 1}\nmesh: {nx: -3, ny: 2}\nfluid: {model: newtonian, viscosity: 1}\n"),
      "x.yaml: mesh.nx: must be an integer >= 1, got -3");
  EXPECT_EQ(error_of(""),
            "x.yaml: the case file is empty (expected a mapping: name, domain, mesh, fluid, ...)");
  EXPECT_NE(error_of("# only a comment\n").find("the case file is empty"), std::string::npos);
  EXPECT_NE(error_of("mesh: {nx: 1\n").find("x.yaml: line 2, column 1: YAML syntax error"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kMinimal) + "time: {dt: 0.1, end: 1}\noutput: {interval: 0.25}\n")
                .find("output.interval: must be a whole multiple of time.dt = 0.1, got 0.25"),
            std::string::npos);
  // octal-looking integers are decimal
  EXPECT_EQ(parse_case(kMinimal, "m.yaml", {"mesh.nx=010"}).nx, 10);
  EXPECT_NE(error_of(kMinimal, {"mesh.nx=0x10"}).find("expected an integer, got 0x10"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"fluid.viscosity=.inf"}).find("fluid.viscosity"), std::string::npos);
}

TEST(CaseFile, CollocationRetraction) {
  const std::string base = std::string(kMinimal) + "particles: {radius: 0.4, list: [{x: 2, y: 0.5}]}\n";
  // h_x = 4 / 8 = 0.5: |alpha| < R / h_x = 0.8
  EXPECT_EQ(
      parse_case(base, "r.yaml", {"particles.collocation_retraction=-0.25"}).particles.collocation_retraction,
      -0.25);
  EXPECT_EQ(
      error_of(base, {"particles.collocation_retraction=1"}),
      "x.yaml: particles.collocation_retraction: must satisfy |alpha| h_x < R for every particle (the points "
      "at R - alpha h_x, h_x = domain.length / mesh.nx = 0.5, smallest R = 0.4): |alpha| < 0.8, got 1 "
      "(from --set particles.collocation_retraction=1)");
  EXPECT_NE(error_of(base, {"particles.collocation_retraction=a"}).find("expected a number, got a"),
            std::string::npos);
  // the dump writes a given value and comments the default with its value for the case's radius
  const std::string given = dump_case(parse_case(base, "r.yaml", {"particles.collocation_retraction=0.125"}));
  EXPECT_NE(given.find("  collocation_retraction: 0.125\n"), std::string::npos) << given;
  const std::string dflt = dump_case(parse_case(base, "r.yaml"));
  EXPECT_NE(dflt.find("  # collocation_retraction: default, alpha(R / h_x, M) as measured"),
            std::string::npos)
      << dflt;
}

TEST(CaseFile, Lubrication) {
  const std::string base = std::string(kMinimal) + "particles: {radius: 0.2, list: [{x: 2, y: 0.5}]}\n";
  const Case dflt = parse_case(base, "l.yaml");
  EXPECT_FALSE(dflt.particles.lubrication.enabled);
  EXPECT_EQ(dflt.particles.lubrication.cutoff, 0.5);
  const Case on = parse_case(base, "l.yaml", {"particles.lubrication={enabled: true, cutoff: 0.25}"});
  EXPECT_TRUE(on.particles.lubrication.enabled);
  EXPECT_EQ(on.particles.lubrication.cutoff, 0.25);
  EXPECT_NE(dump_case(on).find("  lubrication: {enabled: true, cutoff: 0.25}\n"), std::string::npos)
      << dump_case(on);
  for (const char* bad : {"0", "-0.5"})
    EXPECT_EQ(error_of(base, {std::string("particles.lubrication.cutoff=") + bad}),
              std::string("x.yaml: particles.lubrication.cutoff: must be a number > 0 (the gap below which "
                          "lubrication acts, in units of the particle radius), got ") +
                  bad + " (from --set particles.lubrication.cutoff=" + bad + ")");
  EXPECT_NE(error_of(base, {"particles.lubrication.cutoff=half"})
                .find("x.yaml: particles.lubrication.cutoff: expected a number, got half"),
            std::string::npos);
  EXPECT_NE(error_of(base, {"particles.lubrication.enabled=maybe"}).find("particles.lubrication.enabled"),
            std::string::npos);
  EXPECT_NE(error_of(base, {"particles.lubrication.range=1"})
                .find("particles.lubrication.range: unknown key; allowed keys of particles.lubrication: "
                      "enabled, cutoff"),
            std::string::npos)
      << error_of(base, {"particles.lubrication.range=1"});
}

TEST(CaseFile, WellPosedness) {
  // enclosed flow with balanced flux: in at the left, out at the right
  const std::string balanced =
      std::string(kMinimal) +
      "boundaries:\n  left: {type: velocity, value: [1, 0]}\n"
      "  right: [{to: 0.5, type: velocity, value: [2, 0]}, {from: 0.5, type: no_slip}]\n";
  EXPECT_NO_THROW(parse_case(balanced, "b.yaml"));
  // tangential wall velocities carry no flux
  EXPECT_NO_THROW(
      parse_case(std::string(kMinimal) + "boundaries: {top: {type: velocity, value: [3, 0]}}\n", "b.yaml"));
  // net flux, but open: fine
  EXPECT_NO_THROW(
      parse_case(std::string(kMinimal) +
                     "boundaries: {left: {type: velocity, value: [1, 0]}, right: {type: traction_free}}\n",
                 "b.yaml"));
  // net flux, enclosed: ill-posed
  EXPECT_NE(error_of(std::string(kMinimal) + "boundaries: {left: {type: velocity, value: [1, 0]}}\n")
                .find("net outflow"),
            std::string::npos);
  // periodic: left/right ignored (but validated); a wall holding a velocity is needed
  const std::string periodic =
      "domain: {length: 4, height: 1, periodic_x: true}\nmesh: {nx: 8, ny: 4}\n"
      "fluid: {model: newtonian, viscosity: 1}\nbody_force: [1, 0]\n";
  EXPECT_NO_THROW(parse_case(periodic +
                                 "boundaries: {bottom: {type: no_slip}, top: {type: traction_free}, left: "
                                 "{type: traction_free}, right: {type: traction_free}}\n",
                             "p.yaml"));
  EXPECT_NE(error_of(periodic + "boundaries: {bottom: {type: traction_free}, top: {type: traction_free}}\n")
                .find("ill-posed with domain.periodic_x"),
            std::string::npos);
  EXPECT_NE(error_of(periodic + "boundaries: {left: {type: sticky}}\n").find("boundaries.left.type"),
            std::string::npos);
}

TEST(CaseFile, IntervalsOnlyCheckedWithTimeSteps) {
  // end 0: one steady solve, intervals are not checked against dt
  EXPECT_NO_THROW(
      parse_case(std::string(kMinimal) + "time: {dt: 0.1, end: 0}\noutput: {interval: 0.25}\n", "s.yaml"));
  // within 1e-9 relative is a whole multiple
  EXPECT_NO_THROW(parse_case(std::string(kMinimal) + "time: {dt: 0.0025, end: 8}\noutput: {interval: 0.1, "
                                                     "checkpoint_interval: 0.30000000001}\n",
                             "s.yaml"));
}

TEST(CaseFile, BuiltinCases) {
  const auto list = moldfill::io::builtin_cases();
  std::vector<std::string> names;
  for (const auto& b : list) {
    names.push_back(b.name);
    EXPECT_FALSE(b.description.empty()) << b.name;
    EXPECT_EQ(moldfill::io::load_case(b.name).name, b.name);  // the name key matches the file
  }
  for (const char* required : {"quick", "paper-newtonian", "paper-carreau"})
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  const Case q = moldfill::io::load_case("quick", {"mesh.nx=40"});
  EXPECT_EQ(q.nx, 40);
  EXPECT_TRUE(q.filling.has_value());
  EXPECT_TRUE(q.particles.injection.has_value());
  EXPECT_GT(q.time.end, 0);
  EXPECT_FALSE(q.output.probes.empty());
  EXPECT_EQ(q.output.lines.size(), 1u);
  EXPECT_THROW(moldfill::io::load_case("no-such-case"), std::invalid_argument);
  // a file path
  const Case f = moldfill::io::load_case(std::string(MOLDFILL_SOURCE_DIR) + "/cases/quick.yaml");
  expect_case_eq(f, moldfill::io::load_case("quick"));
}

// README.md's table of built-in cases names every case compiled into the binary (between
// "Built-in cases:" and the next section), each as `name`.
TEST(CaseFile, TheReadmeListsEveryBuiltinCase) {
  std::ifstream in(std::string(MOLDFILL_SOURCE_DIR) + "/README.md");
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t begin = readme.find("Built-in cases:");
  ASSERT_NE(begin, std::string::npos) << "README.md has no 'Built-in cases:' table";
  const std::string table = readme.substr(begin, readme.find("\n## ", begin) - begin);
  for (const auto& b : moldfill::io::builtin_cases())
    EXPECT_NE(table.find("`" + b.name + "`"), std::string::npos)
        << b.name << " is not in README's built-in cases";
}

TEST(CaseFile, GivenKeysAreTheKeysTheUserSet) {
  // the keys of the file and of --set, not the defaults (the restart compares these)
  const Case c = parse_case(kMinimal, "minimal.yaml", {"time.end=2"});
  const std::set<std::string> expected = {"domain",          "domain.length", "domain.height", "mesh",
                                          "mesh.nx",         "mesh.ny",       "fluid",         "fluid.model",
                                          "fluid.viscosity", "time",          "time.end"};
  EXPECT_EQ(c.given_keys, expected);
  const Case q = moldfill::io::load_case("quick", {"particles.injection.until=null"});
  EXPECT_TRUE(q.given_keys.count("particles.injection.per_set"));
  EXPECT_FALSE(q.given_keys.count("particles.injection.until"));
  EXPECT_EQ(q.particles.injection->until, q.time.end);  // the default
  EXPECT_TRUE(q.given_keys.count("output.lines[0].n"));
}

TEST(CaseFile, EveryEnumSpellingRoundTrips) {
  // each spelling of each enum is read and written back by the same table
  const std::vector<std::pair<std::string, std::string>> keys = {{"solver.linear", "auto"},
                                                                 {"solver.linear", "mumps"},
                                                                 {"solver.linear", "umfpack"},
                                                                 {"solver.reuse", "auto"},
                                                                 {"solver.reuse", "none"},
                                                                 {"filling.dry_walls", "traction_free"},
                                                                 {"filling.dry_walls", "free_slip"},
                                                                 {"particles.injection.on_overlap", "skip"},
                                                                 {"particles.injection.on_overlap", "error"}};
  for (const auto& [key, value] : keys) {
    SCOPED_TRACE(key + "=" + value);
    const Case c = moldfill::io::load_case("quick", {key + "=" + value});
    const std::string leaf = key.substr(key.rfind('.') + 1);
    EXPECT_NE(dump_case(c).find(leaf + ": " + value), std::string::npos) << dump_case(c);
    expect_round_trip(c);
  }
  for (const char* type : {"no_slip", "traction_free", "wetting"}) {
    const Case c =
        parse_case(kMinimal, "minimal.yaml", {std::string("boundaries.right={type: ") + type + "}"});
    EXPECT_NE(dump_case(c).find(std::string("right: {type: ") + type + "}"), std::string::npos)
        << dump_case(c);
  }
  for (const char* model : {"newtonian", "carreau-yasuda", "cross", "power-law"}) {
    const Case c =
        parse_case(kMinimal, "minimal.yaml",
                   {"fluid={model: newtonian, viscosity: 1, eta0: 1, lambda: 1, n: 0.5, a: 2, k: 1}",
                    std::string("fluid.model=") + model});
    EXPECT_EQ(moldfill::rheology::model_name(c.fluid), model);
    EXPECT_NE(dump_case(c).find(std::string("fluid: {model: ") + model), std::string::npos);
  }
}
