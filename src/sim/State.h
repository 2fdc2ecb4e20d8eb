// The state of a run: what a checkpoint holds and what observers read (const) at output times.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "particles/ParticleSet.h"
#include "stokes/Solution.h"
#include "thermal/energy.h"
#include "thermal/frozen_layer.h"

namespace moldfill::sim {

struct FrontDiagnostics {
  double fluid_volume = 0;
  double front_x_center = 0;
  double front_x_wall = 0;
  double phi_min = 1, phi_max = 1;
};

/// Run-wide totals (summary.json), part of the state so that a restart continues them.
struct RunTotals {
  long picard_total = 0;
  int picard_max = 0;
  int factorizations = 0;
  int analyses = 0;
  int max_concentration_substeps = 1;
  long skipped_injections = 0;
  int particles_removed = 0;  // centres that left through the traction-free outlet
  int dropped_points_max = 0;
  double worst_overlap = 0, worst_penetration = 0;
  double phi_min = 1, phi_max = 1;  // over every output time
};

/// Where the particle injection stands: the next id, the sets so far, the generator and pattern.
struct InjectionState {
  int next_id = 0;
  int n_sets = 0;
  std::mt19937_64 rng;
  std::vector<std::array<double, 2>> pattern;  // same_pattern: drawn once
};

struct State {
  double t = 0;
  int step = 0;
  /// Pseudo-concentration, Q1disc: 4 values per element e at phi[4e + k], k as in fe::Q1.
  /// Empty when the case has no filling section (all fluid, φ ≡ 1).
  std::vector<double> phi;
  /// Wetted marks per Q2 node (1 wetted); empty without filling.
  std::vector<char> wetted;
  /// The flow solved at time t (u^n, p^n).
  stokes::FlowSolution flow;
  /// Particles X^n, Θ^n with U^n, ω^n and the loads of the solve at t^n (and the AB2 history).
  particles::ParticleSet particles;
  /// Flow-front diagnostics of φ^n (docs/method.md §5 front.csv), updated before every output.
  FrontDiagnostics front;
  /// Time integral of the outflow ∫ φ u·n through every boundary but the inlet (docs/method.md §1).
  double fluid_lost = 0;
  /// ∫φ at t = 0 (the "initial" of volume = initial + Q t − fluid_lost).
  double initial_volume = 0;
  InjectionState injection;
  RunTotals totals;
  /// θ = (T − T_w)/(T_m − T_w), Q1disc like φ; empty without a thermal section.
  std::vector<double> theta;
  /// The energy identity's terms summed over the steps so far (docs/method.md §7), and ∫c*θ at t = 0.
  thermal::EnergyBudget energy;
  double initial_energy = 0;
  /// frozen.csv's rows at the stations (thermal runs), updated before every output from θ, φ and the
  /// flow: derived, so not in the checkpoints (a restart recomputes them at its first output).
  std::vector<thermal::StationRow> stations;
};

/// Timing and solver statistics of one step (one row of log.csv).
struct StepStats {
  int step = 0;
  double t = 0;
  double seconds = 0;
  int picard_iterations = 0;
  int n_particles = 0;
  int overlaps = 0;
  int wall_penetrations = 0;
  int points_outside = 0;
  int dropped_points = 0;
  int skipped_injections = 0;
  int concentration_substeps = 0;      // RK3 substeps taken by the CFL check (1: none needed)
  int concentration_substeps_cfl = 0;  // those the linear-stability bound alone asks for
  long limited_elements = 0;           // elements scaled by the φ limiter, summed over the stages
  double t_thermal = 0;                // the energy equation (transport, assembly, factorization, solve)
  bool stages_timed = true;            // false for a step read back from log.csv on a restart (no breakdown)
  // stage breakdown (seconds)
  double t_assembly = 0, t_analysis = 0, t_factorization = 0, t_solve = 0, t_concentration = 0,
         t_particles = 0, t_output = 0;
};

/// Reads the state at output times; never changes it. Implemented in io/.
class Observer {
 public:
  virtual ~Observer() = default;
  /// Called once before the first step.
  virtual void on_start(const State&) {}
  /// Called at checkpoint times and at the start of the last step, at the start of a step (before
  /// stage 0): the state to restart from.
  virtual void on_checkpoint(const State&) {}
  /// Called at every step right after the flow solve (X^n with U^n at t^n), before the outputs of
  /// an output step: per-step detectors (the first wall contacts of wall_contacts.csv).
  virtual void on_solve(const State&) {}
  /// Called at every output time with a consistent state (φ^n, X^n, u^n at t^n).
  virtual void on_output(const State&) {}
  /// Called after every step with its statistics.
  virtual void on_step(const StepStats&) {}
  /// Called once at the end with all step statistics.
  virtual void on_finish(const State&, const std::vector<StepStats>&) {}
};

}  // namespace moldfill::sim
