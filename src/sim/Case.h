// The typed, validated case (README.md "Writing a case"; the keys are tabled in io/case_schema.h). Parsed
// once from YAML by io/; nothing downstream sees YAML. Defaults here are the documented defaults of the case
// file.
#pragma once

#include <array>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "particles/ParticleSet.h"
#include "rheology/Viscosity.h"
#include "stokes/BoundaryConditions.h"
#include "stokes/Lubrication.h"
#include "thermal/ThermalSpec.h"

namespace moldfill::sim {

// Boundary condition types live with the Stokes module that applies them.
using stokes::BcSegment;
using stokes::BcType;
using stokes::Boundaries;
using stokes::DryWalls;
using stokes::SideBc;
/// particles.lubrication: {enabled, cutoff} (docs/method.md "Unresolved gaps")
using stokes::LubricationSpec;

struct Filling {
  double inlet_velocity = 1;
  double buffer_length = 1;
  std::optional<double> initial_fill_length;  // default: buffer_length
  DryWalls dry_walls = DryWalls::traction_free;
  double fill_length() const { return initial_fill_length.value_or(buffer_length); }
};

using Motion = particles::Motion;

struct ParticleSpec {
  double x = 0, y = 0;
  std::optional<double> radius;  // default particles.radius
  Motion motion = Motion::free;
  std::array<double, 2> velocity{0, 0};
  double omega = 0;
};

struct Injection {
  int per_set = 0;
  double interval = 1;
  double until = 0;
  unsigned seed = 1;
  bool same_pattern = true;
  double min_gap = 0;
  bool on_overlap_error = false;  // on_overlap: skip (false) | error (true)
};

struct RandomPlacement {
  int count = 0;
  std::array<double, 2> region{0, 0};  // x range
  unsigned seed = 1;
  double min_gap = 0;
};

struct Repulsion {
  bool enabled = false;
  double range = 0;     // gap below which it acts (default: set by validation)
  double strength = 0;  // force scale
};

struct Particles {
  bool given = false;
  double radius = 0.025;
  std::optional<int> collocation_points;  // default ⌈8 R / h_e⌉
  /// α: the collocation points at radius R − α h_x (h_x = length / nx); default
  /// particles::default_collocation_retraction(R / h_x, M)
  std::optional<double> collocation_retraction;
  std::optional<Injection> injection;
  std::optional<RandomPlacement> random;
  Repulsion repulsion;
  LubricationSpec lubrication;
  std::vector<ParticleSpec> list;
};

struct TimeSpec {
  double dt = 0.01;
  double end = 0;  // 0: one steady solve
  /// The most steps of dt that the end time or any interval may span (docs/decisions.md).
  static constexpr long long max_steps = 1'000'000'000;
};

enum class LinearSolverKind { automatic, mumps, umfpack };

struct SolverSpec {
  LinearSolverKind linear = LinearSolverKind::automatic;
  double picard_tol = 1e-6;
  int picard_max_iter = 50;
  bool reuse = true;        // reuse: auto (true) | none (false)
  bool phi_limiter = true;  // bounded φ (docs/limiter.md); false: the unlimited scheme of before
  // energy: auto (true: the transient θ system by conjugate gradients, the factorization where they
  // would cost more) | direct (false: the factorization every step, the program of before)
  bool energy_cg = true;
};

struct LineProbe {
  std::array<double, 2> from{0, 0}, to{0, 0};
  int n = 2;
};

struct OutputSpec {
  std::optional<double> interval;  // default: end time (one output at the end, plus t = 0)
  bool fields = true;
  bool figures = true;
  std::optional<double> checkpoint_interval;
  std::vector<std::array<double, 2>> probes;
  std::vector<LineProbe> lines;
};

struct Case {
  std::string name = "unnamed";
  double length = 1, height = 1;
  bool periodic_x = false;
  int nx = 10, ny = 10;
  /// mesh.wall_cell: the first row's height at both walls, rows graded toward the centre line
  /// (docs/method.md "Graded rows"); absent: uniform rows.
  std::optional<double> wall_cell;
  rheology::FluidModel fluid = rheology::Newtonian{1.0};
  double air_viscosity = 1e-3;
  std::array<double, 2> body_force{0, 0};
  std::optional<Filling> filling;
  Boundaries boundaries;
  Particles particles;
  /// thermal: the energy equation (docs/method.md §7); absent: isothermal.
  std::optional<thermal::ThermalSpec> thermal;
  TimeSpec time;
  SolverSpec solver;
  OutputSpec output;
  /// The key paths the case file (with --set) gave, e.g. "particles.injection.until" (list elements
  /// as "lines[0].n"); every other value is a default (io/case_schema.h).
  std::set<std::string> given_keys;
};

}  // namespace moldfill::sim
