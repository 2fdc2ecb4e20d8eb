#include "sim/Simulation.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "concentration/concentration.h"

namespace moldfill::sim {

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
linalg::Backend backend_of(const Case& c) {
  return c.solver.linear == LinearSolverKind::umfpack ? linalg::Backend::umfpack : linalg::Backend::mumps;
}
}  // namespace

Simulation::Simulation(const Case& c)
    : case_(c), grid_(c.nx, c.ny, c.length, c.height, c.periodic_x), stokes_(grid_, backend_of(c)) {
  const double dt = c.time.dt;
  n_steps_ = c.time.end > 0 ? static_cast<int>(std::llround(c.time.end / dt)) : 0;
  const double interval = c.output.interval.value_or(c.time.end);
  output_every_ = interval > 0 ? std::max(1, static_cast<int>(std::llround(interval / dt))) : 0;
  if (c.filling) {
    state_.phi = concentration::project_initial_fill(grid_, c.filling->fill_length());
    state_.wetted.assign(grid_.n_q2_nodes(), 0);
    dg_ = std::make_unique<concentration::DgAdvection>(grid_);
    inflow_ = concentration::filling_inflow();
    const double d = c.filling->buffer_length;
    for (int I = 0; I < grid_.n_q2_cols(); ++I) {
      if (grid_.q2_node_position(I, 0)[0] < d - 1e-12 * c.length) continue;
      bottom_nodes_.push_back(grid_.q2_node(I, 0));
      top_nodes_.push_back(grid_.q2_node(I, grid_.n_q2_rows() - 1));
    }
    state_.initial_volume = concentration::fluid_volume(grid_, state_.phi);
  } else {
    state_.initial_volume = c.length * c.height;
  }
}

double Simulation::flow_rate() const {
  return case_.filling ? case_.filling->inlet_velocity * case_.height : 0.0;
}

bool Simulation::is_output_step(int step) const {
  if (step == 0 || step == n_steps_) return true;
  return output_every_ > 0 && step % output_every_ == 0;
}

void Simulation::update_wetting() {
  if (state_.phi.empty()) return;
  const auto nodal = concentration::nodal_mean_phi_q2(grid_, state_.phi);
  for (const auto* row : {&bottom_nodes_, &top_nodes_})
    for (int n : *row)
      if (nodal[n] >= 0.5) state_.wetted[n] = 1;
}

void Simulation::solve_flow(StepStats& st) {
  const auto bc = stokes::make_constraints(
      grid_, case_.boundaries, case_.filling ? case_.filling->dry_walls : stokes::DryWalls::traction_free,
      state_.wetted);
  stokes::BodyForce f;
  f.uniform = case_.body_force;
  stokes::SolveTimes times;
  state_.flow = stokes::solve_flow(stokes_, case_.fluid, case_.air_viscosity, state_.phi, f, bc, state_.flow,
                                   {case_.solver.picard_tol, case_.solver.picard_max_iter}, times);
  st.picard_iterations = times.iterations;
  st.t_assembly += times.assembly;
  st.t_analysis += times.analysis;
  st.t_factorization += times.factorization;
  st.t_solve += times.solve;
  totals_.picard_total += times.iterations;
  totals_.picard_max = std::max(totals_.picard_max, times.iterations);
  totals_.factorizations = stokes_.solver().stats().factorizations;
  totals_.analyses = stokes_.solver().stats().analyses;
}

void Simulation::update_front() {
  auto& fr = state_.front;
  if (state_.phi.empty()) {
    fr = {case_.length * case_.height, case_.length, case_.length, 1, 1};
    return;
  }
  fr.fluid_volume = concentration::fluid_volume(grid_, state_.phi);
  fr.front_x_center = concentration::front_x_center(grid_, state_.phi);
  auto furthest = [&](const std::vector<int>& row) {
    double x = case_.filling->buffer_length;
    for (int n : row)
      if (state_.wetted[n]) x = std::max(x, 0.5 * (n % grid_.n_q2_cols()) * grid_.hx());
    return x;
  };
  fr.front_x_wall = std::min(furthest(bottom_nodes_), furthest(top_nodes_));
  const auto [lo, hi] = concentration::phi_range(state_.phi);
  fr.phi_min = lo;
  fr.phi_max = hi;
  totals_.phi_min = std::min(totals_.phi_min, lo);
  totals_.phi_max = std::max(totals_.phi_max, hi);
}

void Simulation::run(const std::vector<Observer*>& observers) {
  for (auto* o : observers) o->on_start(state_);
  std::vector<StepStats> all;
  const double dt = case_.time.dt;
  for (int n = state_.step;; ++n) {
    const double t0 = now();
    StepStats st;
    st.step = n;
    st.t = state_.t;
    update_wetting();  // 0
    solve_flow(st);    // 1
    if (is_output_step(n)) {
      const double to = now();
      update_front();
      for (auto* o : observers) o->on_output(state_);
      st.t_output = now() - to;
    }
    if (n >= n_steps_) {
      st.seconds = now() - t0;
      all.push_back(st);
      for (auto* o : observers) o->on_step(st);
      break;
    }
    if (dg_) {  // 2
      const double tc = now();
      dg_->set_velocity(state_.flow, inflow_);
      const auto r = concentration::advance_concentration(*dg_, state_.phi, dt);
      state_.fluid_lost += r.fluid_lost;
      st.concentration_substeps = r.n_substeps;
      totals_.max_concentration_substeps = std::max(totals_.max_concentration_substeps, r.n_substeps);
      st.t_concentration = now() - tc;
    }
    // 3, 4: particles and injection (particle issue)
    state_.step = n + 1;
    state_.t = (n + 1) * dt;
    st.seconds = now() - t0;
    all.push_back(st);
    for (auto* o : observers) o->on_step(st);
  }
  for (auto* o : observers) o->on_finish(state_, all);
}

}  // namespace moldfill::sim
