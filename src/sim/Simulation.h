// One run of a case: the State and the time loop in the order of docs/method.md §2, written once here.
//
//   per step n (t^n = n Δt):
//     0  wetting marks from φ^n (wall nodes whose mean trace φ ≥ 0.5 stay wetted)
//     1  augmented Stokes solve with φ^n, X^n  -> u^n, p^n   (Picard loop if shear-thinning)
//        outputs at t^n (observers read one consistent state); stop after the last output time
//     2  φ^{n+1} by DG + TVD-RK3 with u^n frozen
//     3  particles X^{n+1} by AB2        (particle issue)
//     4  injection at multiples of t_add (particle issue)
//     5  θ^{n+1} (with thermal): transport by u^n as φ, then implicit diffusion and heating with the
//        materials of t^{n+1} (φ^{n+1}, X^{n+1}); time.end = 0: steady flow and θ together
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "concentration/DgAdvection.h"
#include "mesh/Grid.h"
#include "sim/Case.h"
#include "sim/State.h"
#include "stokes/StokesSystem.h"
#include "thermal/EnergyOperator.h"
#include "thermal/Materials.h"

namespace moldfill::sim {

class Simulation {
 public:
  explicit Simulation(const Case& c);
  /// Continue from a checkpointed state (φ, particles with AB2 history, injection, totals, t, step).
  Simulation(const Case& c, State restored);

  const Case& config() const { return case_; }
  const mesh::Grid& grid() const { return grid_; }
  const State& state() const { return state_; }
  const RunTotals& totals() const { return state_.totals; }
  /// Number of steps of the run (0 for a steady solve).
  int n_steps() const { return n_steps_; }
  /// ∫ c* θ of the state now (0 without thermal), for the energy identity (docs/method.md §7).
  double energy_now() const;
  /// The energy equation's implicit solver so far (null without thermal): its CG and direct solves.
  const thermal::EnergyOperator* energy_operator() const { return energy_.get(); }
  /// Inlet flow rate Q = U h (0 without filling).
  double flow_rate() const;

  /// Runs to the end time, calling the observers. Throws on a failed solve, a NaN, a Picard
  /// iteration that does not converge.
  void run(const std::vector<Observer*>& observers);

  // --- stop request (SIGINT/SIGTERM, app/run.cpp) ------------------------------------------
  /// Polled between steps. When it returns true, run() calls on_checkpoint with the state at the
  /// start of the next step and returns without on_finish; stopped() is then true.
  void set_stop_request(std::function<bool()> f) { stop_request_ = std::move(f); }
  bool stopped() const { return stopped_; }

 private:
  void run_steps(const std::vector<Observer*>& observers);
  void update_wetting();
  void solve_flow(StepStats& st);
  void update_front();
  void update_stations();  // state_.stations (thermal runs)
  void add_initial_particles();
  void inject_set(int set_number);
  stokes::RigidRings build_rings() const;
  void remove_departed();
  void apply_repulsion(stokes::RigidRings& rr) const;
  bool is_output_step(int step) const;
  // the energy equation (docs/method.md §7)
  void setup_thermal();
  stokes::FlowProblem flow_problem(stokes::RigidRings* rings) const;
  thermal::Materials materials(std::span<const double> phi) const;
  thermal::WallCondition wall_condition() const;
  concentration::DgAdvection& theta_transport();
  void advance_theta(std::span<const double> phi_old, const thermal::Materials& mat_old, StepStats& st);
  void solve_steady(StepStats& st);

  Case case_;
  mesh::Grid grid_;
  State state_;
  int n_steps_ = 0, output_every_ = 0;
  stokes::StokesSystem stokes_;
  std::unique_ptr<concentration::DgAdvection> dg_;
  concentration::BoundaryInflow inflow_;       // φ's inflow values
  std::vector<int> bottom_nodes_, top_nodes_;  // Q2 wall-row nodes with x >= d (mold walls)
  std::unique_ptr<thermal::EnergyOperator> energy_;
  std::unique_ptr<concentration::DgAdvection> theta_dg_;  // θ's own transport when φ's has another form
  concentration::BoundaryInflow theta_inflow_;
  std::vector<double> dissipation_;  // η* γ̇² of u^n at the quadrature points (with viscous heating)
  int inject_every_ = 0, checkpoint_every_ = 0;
  std::function<bool()> stop_request_;
  bool stopped_ = false;
  const char* stage_ = "the set-up";  // what the running step is doing, for an out-of-memory message
};

}  // namespace moldfill::sim
