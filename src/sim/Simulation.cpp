#include "sim/Simulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>

#include "concentration/concentration.h"
#include "particles/placement.h"
#include "particles/retraction.h"
#include "sim/start_check.h"
#include "stokes/Picard.h"
#include "stokes/QuadratureViscosity.h"
#include "thermal/energy.h"

namespace moldfill::sim {

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
/// phi_limiter: the limiter with the mean-conservative form (docs/limiter.md, the choice measured
/// in docs/decisions.md); false: the conservative form unlimited, the scheme of before.
concentration::DgAdvection::Form concentration_form(const Case& c) {
  using F = concentration::DgAdvection::Form;
  return c.solver.phi_limiter ? F::mean_conservative : F::conservative;
}
/// interval / dt as a whole number of steps, computed in 64 bits and bounded (TimeSpec::max_steps):
/// a count that an int cannot hold is an error, never a wrapped number.
int steps_of(const char* key, double interval, double dt) {
  const double k = std::round(interval / dt);
  if (!(k >= 0 && k <= static_cast<double>(TimeSpec::max_steps)))
    throw std::invalid_argument(
        fmt::format("{}: {} is {} steps of time.dt = {}; at most {} steps are allowed", key, interval, k, dt,
                    TimeSpec::max_steps));
  static_assert(TimeSpec::max_steps <= std::numeric_limits<int>::max());
  return static_cast<int>(static_cast<long long>(k));
}
linalg::Backend backend_of(const Case& c) {
  return c.solver.linear == LinearSolverKind::umfpack ? linalg::Backend::umfpack : linalg::Backend::mumps;
}
}  // namespace

Simulation::Simulation(const Case& c)
    : case_(c),
      grid_(c.nx, c.ny, c.length, c.height, c.periodic_x, c.wall_cell),
      stokes_(grid_, backend_of(c)) {
  const double dt = c.time.dt;
  if (!(dt > 0)) throw std::invalid_argument(fmt::format("time.dt: must be positive, got {}", dt));
  n_steps_ = c.time.end > 0 ? steps_of("time.end", c.time.end, dt) : 0;
  const double interval = c.output.interval.value_or(c.time.end);
  output_every_ = interval > 0 ? std::max(1, steps_of("output.interval", interval, dt)) : 0;
  if (c.filling) {
    state_.phi = concentration::project_initial_fill(grid_, c.filling->fill_length());
    state_.wetted.assign(grid_.n_q2_nodes(), 0);
    dg_ = std::make_unique<concentration::DgAdvection>(grid_, concentration_form(c));
    std::array<double, 4> phi_ext{};  // φ_ext = 1 on the inlet x = 0, 0 on any other inflow boundary
    phi_ext[static_cast<int>(mesh::Side::left)] = 1;
    inflow_ = concentration::side_inflow(phi_ext);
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
  if (c.particles.injection)
    inject_every_ =
        std::max(1, steps_of("particles.injection.interval", c.particles.injection->interval, dt));
  if (c.output.checkpoint_interval && *c.output.checkpoint_interval > 0)
    checkpoint_every_ =
        std::max(1, steps_of("output.checkpoint_interval", *c.output.checkpoint_interval, dt));
  stokes_.set_reuse(c.solver.reuse);
  add_initial_particles();
  check_particles_can_start(c, grid_, state_.particles);  // a case that cannot start is refused now
  if (c.thermal) setup_thermal();
}

Simulation::Simulation(const Case& c, State restored) : Simulation(c) {
  if (restored.phi.size() != state_.phi.size() || restored.wetted.size() != state_.wetted.size() ||
      restored.theta.size() != state_.theta.size())
    throw std::invalid_argument("restart: the checkpoint's fields do not match the case's mesh");
  state_ = std::move(restored);
}

namespace {
int collocation_points(const Case& c, const mesh::Grid& g, double radius) {
  return c.particles.collocation_points.value_or(
      particles::default_collocation_points(radius, g.hx(), g.hy_max()));  // graded: h_x (docs/decisions.md)
}
}  // namespace

void Simulation::add_initial_particles() {
  const auto& pc = case_.particles;
  auto& P = state_.particles;
  for (const auto& s : pc.list) {
    const double R = s.radius.value_or(pc.radius);
    P.add(state_.injection.next_id++, 0, s.x, s.y, R, collocation_points(case_, grid_, R), s.motion,
          s.velocity, s.omega);
  }
  if (pc.random) {
    const auto& r = *pc.random;
    const particles::Circle shape{pc.radius};
    particles::add_random_particles(P, grid_, {shape, collocation_points(case_, grid_, shape.radius), 0},
                                    r.count, r.region, r.min_gap, r.seed, state_.injection.next_id);
  }
  if (pc.injection) {
    const auto& inj = *pc.injection;
    state_.injection.rng.seed(inj.seed);
    inject_set(1);  // the first set at t = 0
  }
}

void Simulation::inject_set(int set_number) {
  const auto& inj = *case_.particles.injection;
  const particles::Circle shape{case_.particles.radius};
  auto& js = state_.injection;
  if (js.pattern.empty() || !inj.same_pattern) {
    const auto reg =
        particles::injection_region(case_.filling->buffer_length, case_.height, shape, inj.min_gap);
    js.pattern = particles::place_random(inj.per_set, reg, shape, inj.min_gap, particles::x_period(grid_),
                                         js.rng, "particles.injection");
  }
  state_.totals.skipped_injections += particles::add_injected_set(
      state_.particles, grid_, {shape, collocation_points(case_, grid_, shape.radius), set_number},
      js.pattern, inj.min_gap, inj.on_overlap_error, state_.t, js.next_id);
  js.n_sets = set_number;
}

stokes::RigidRings Simulation::build_rings() const {
  const auto& P = state_.particles;
  stokes::RigidRings rr;
  rr.rings.resize(P.size());
  for (int i = 0; i < P.size(); ++i) {
    auto& r = rr.rings[i];
    r.id = P.id[i];
    r.shape = P.shape(i);
    r.free = P.motion[i] == particles::Motion::free;
    if (!r.free) r.velocity = {P.u[i], P.v[i], P.omega[i]};
    r.first_point = static_cast<int>(rr.points.size());
    r.n_points = P.n_points[i];
    const auto offsets =
        stokes::ring_offsets(grid_, r.shape, r.n_points,
                             particles::collocation_alpha(case_.particles.collocation_retraction,
                                                          r.shape.radius, grid_.hx(), r.n_points),
                             P.y[i]);
    r.inset = stokes::least_inset(r.shape, offsets);
    for (const auto& off : offsets) {
      stokes::RingPoint pt;
      pt.rx = off[0];
      pt.ry = off[1];
      pt.x = grid_.wrap_x(P.x[i] + off[0]);
      pt.y = P.y[i] + off[1];
      pt.particle = i;
      rr.points.push_back(pt);
    }
  }
  apply_repulsion(rr);
  return rr;
}

// Optional short-range repulsion (off in the reference cases): F = strength (1 − gap/range)²
// along the line of centres for gaps below range, against the walls likewise.
void Simulation::apply_repulsion(stokes::RigidRings& rr) const {
  const auto& rep = case_.particles.repulsion;
  if (!rep.enabled) return;
  const auto& P = state_.particles;
  auto force = [&](double gap) {
    return gap < rep.range ? rep.strength * std::pow(1 - std::max(gap, 0.0) / rep.range, 2) : 0.0;
  };
  const double period = particles::x_period(grid_);
  for (int i = 0; i < P.size(); ++i) {
    for (int j = i + 1; j < P.size(); ++j) {
      const auto s = particles::separation(P.centre(i), P.centre(j), period);
      const double f = force(particles::gap(P.shape(i), P.shape(j), s));
      if (f == 0 || s.distance == 0) continue;
      rr.rings[i].external[0] -= f * s.dx / s.distance, rr.rings[i].external[1] -= f * s.dy / s.distance;
      rr.rings[j].external[0] += f * s.dx / s.distance, rr.rings[j].external[1] += f * s.dy / s.distance;
    }
    const auto wall = P.shape(i).wall_gaps(P.y[i], case_.height);
    rr.rings[i].external[1] += force(wall.bottom) - force(wall.top);
  }
}

void Simulation::remove_departed() {
  auto& P = state_.particles;
  const bool outlet_open = !case_.periodic_x && !case_.boundaries.right.segments.empty() &&
                           case_.boundaries.right.segments.front().type == stokes::BcType::traction_free;
  for (int i = P.size() - 1; i >= 0; --i) {
    const bool out_x = !case_.periodic_x && (P.x[i] > case_.length || P.x[i] < 0);
    const bool out_y = P.y[i] < 0 || P.y[i] > case_.height;
    if (!out_x && !out_y) continue;
    if (out_x && !out_y && P.x[i] > case_.length && outlet_open) {
      P.remove(i);
      ++state_.totals.particles_removed;
      continue;
    }
    throw std::runtime_error(
        fmt::format("particle {} left the domain through a wall at t = {:g} (centre ({}, {}))", P.id[i],
                    state_.t, P.x[i], P.y[i]));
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

stokes::FlowProblem Simulation::flow_problem(stokes::RigidRings* rings) const {
  stokes::FlowProblem problem{
      case_.fluid,
      case_.air_viscosity,
      state_.phi,
      stokes::make_constraints(grid_, case_.boundaries,
                               case_.filling ? case_.filling->dry_walls : stokes::DryWalls::traction_free,
                               state_.wetted),
      {case_.body_force, {}},
      rings,
      case_.particles.lubrication};
  if (case_.thermal) {
    problem.theta = state_.theta;
    problem.shift = case_.thermal->shift;
    problem.no_flow = case_.thermal->no_flow;
  }
  return problem;
}

void Simulation::solve_flow(StepStats& st) {
  auto rr = build_rings();
  const stokes::FlowProblem problem = flow_problem(&rr);
  // counted as increments, so that a restarted run continues the checkpoint's totals
  const int factorizations0 = stokes_.solver().stats().factorizations,
            analyses0 = stokes_.solver().stats().analyses;
  auto result =
      stokes::solve_flow(stokes_, problem, state_.flow,
                         {case_.solver.picard_tol, case_.solver.picard_max_iter, case_.solver.reuse});
  state_.flow = std::move(result.flow);
  if (case_.thermal && case_.thermal->brinkman > 0)
    dissipation_ = stokes::quadrature_dissipation(grid_, problem, state_.flow);
  const stokes::SolveTimes& times = result.times;
  auto& P = state_.particles;
  for (int i = 0; i < P.size(); ++i) {
    const auto& r = rr.rings[i];
    if (r.free) P.u[i] = r.velocity[0], P.v[i] = r.velocity[1], P.omega[i] = r.velocity[2];
    // a free ring's load is zero by construction (Σλ = 0 is one of its rows): report that exactly,
    // not the round-off of the multipliers (with repulsion it is minus the external load)
    const bool exact_zero = r.free && r.external == std::array<double, 3>{0, 0, 0};
    P.fx[i] = exact_zero ? 0.0 : r.load[0];
    P.fy[i] = exact_zero ? 0.0 : r.load[1];
    P.torque[i] = exact_zero ? 0.0 : r.load[2];
  }
  const auto contacts = particles::detect_contacts(P, grid_);
  st.n_particles = P.size();
  st.overlaps = contacts.overlaps;
  st.wall_penetrations = contacts.wall_penetrations;
  st.points_outside = rr.points_outside;
  st.dropped_points = rr.dropped_points;
  state_.totals.dropped_points_max = std::max(state_.totals.dropped_points_max, rr.dropped_points);
  state_.totals.worst_overlap = std::max(state_.totals.worst_overlap, contacts.worst_overlap);
  state_.totals.worst_penetration = std::max(state_.totals.worst_penetration, contacts.worst_penetration);
  st.picard_iterations = times.iterations;
  st.t_assembly += times.assembly;
  st.t_analysis += times.analysis;
  st.t_factorization += times.factorization;
  st.t_solve += times.solve;
  st.t_particles += times.rank_rule;
  state_.totals.picard_total += times.iterations;
  state_.totals.picard_max = std::max(state_.totals.picard_max, times.iterations);
  state_.totals.factorizations += stokes_.solver().stats().factorizations - factorizations0;
  state_.totals.analyses += stokes_.solver().stats().analyses - analyses0;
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
  state_.totals.phi_min = std::min(state_.totals.phi_min, lo);
  state_.totals.phi_max = std::max(state_.totals.phi_max, hi);
}

void Simulation::update_stations() {
  state_.stations.clear();
  if (!case_.thermal) return;
  const auto mat = materials(state_.phi);
  const auto wall = wall_condition();
  const double d = case_.filling ? case_.filling->buffer_length : 0.0;
  for (double x : thermal::station_positions(*case_.thermal, d, case_.length))
    state_.stations.push_back(thermal::measure_station(grid_, mat, wall, state_.theta, state_.phi,
                                                       state_.flow.velocity, case_.thermal->no_flow, x));
}

void Simulation::run(const std::vector<Observer*>& observers) {
  // A failure inside a step (a singular or non-finite solve, a Picard loop that does not converge,
  // a particle through a wall, a full disk) stops the run naming the step, the time and the cause;
  // the checkpoints written so far stay.
  try {
    run_steps(observers);
  } catch (const std::bad_alloc&) {
    // what was being allocated: the stage, and the sizes that make it large
    long points = 0;
    for (const int m : state_.particles.n_points) points += m;
    throw std::runtime_error(fmt::format(
        "step {} (t = {:g}): out of memory (std::bad_alloc) in {}: the mesh ({} x {} elements, {} velocity "
        "and pressure unknowns) or particles.collocation_points ({} points on {} particles) is too large "
        "for the memory available",
        state_.step, state_.t, stage_, case_.nx, case_.ny,
        stokes_.n_velocity_dofs() + stokes_.n_pressure_dofs(), points, state_.particles.size()));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("step {} (t = {:g}): {}", state_.step, state_.t, e.what()));
  }
}

namespace {
/// MOLDFILL_TEST_BAD_ALLOC=step:N: std::bad_alloc in the flow solve of step N (the out-of-memory
/// message of a step, tested without exhausting the machine's memory).
int test_bad_alloc_step() {
  static const int step = [] {
    const char* env = std::getenv("MOLDFILL_TEST_BAD_ALLOC");
    return env && std::string(env).rfind("step:", 0) == 0 ? std::atoi(env + 5) : -1;
  }();
  return step;
}
}  // namespace

void Simulation::run_steps(const std::vector<Observer*>& observers) {
  for (auto* o : observers) o->on_start(state_);
  std::vector<StepStats> all;
  const double dt = case_.time.dt;
  const int first = state_.step;
  for (int n = first;; ++n) {
    const double t0 = now();
    stage_ = "the checkpoint";
    if (n != first && stop_request_ && stop_request_()) {  // stop: a checkpoint of this step's start
      for (auto* o : observers) o->on_checkpoint(state_);
      stopped_ = true;
      return;
    }
    // Checkpoint at the start of the step; every reuse of solver state across steps starts anew
    // here, so a restarted run equals an uninterrupted one bit for bit (docs/method.md §2). The last step's
    // start is checkpointed too (without the reset: a longer run has none there), so that a
    // finished run continues to a later end; its continuation's fresh solver state gives the
    // same bits as the reused one (docs/decisions.md, "Continuing a finished run").
    if (checkpoint_every_ > 0 && n % checkpoint_every_ == 0 && n < n_steps_) {
      stokes_.reset_reuse();
      if (n != first)
        for (auto* o : observers) o->on_checkpoint(state_);
    } else if (checkpoint_every_ > 0 && n == n_steps_ && n != first) {
      for (auto* o : observers) o->on_checkpoint(state_);
    }
    StepStats st;
    st.step = n;
    st.t = state_.t;
    stage_ = "the wetting marks";
    update_wetting();  // 0
    stage_ = "the flow solve (assembly and sparse factorization of the Stokes system with the rings)";
    if (n == test_bad_alloc_step()) throw std::bad_alloc();
    if (n_steps_ == 0 && case_.thermal)
      solve_steady(st);  // the steady flow and θ together
    else
      solve_flow(st);  // 1
    for (auto* o : observers) o->on_solve(state_);
    if (is_output_step(n)) {
      stage_ = "the output (probes, fields, particles, figure data)";
      const double to = now();
      update_front();
      update_stations();
      for (auto* o : observers) o->on_output(state_);
      st.t_output = now() - to;
    }
    if (n >= n_steps_) {
      st.seconds = now() - t0;
      all.push_back(st);
      for (auto* o : observers) o->on_step(st);
      break;
    }
    // θ's step needs φ^n and the materials of t^n (the energy identity) after φ and X have moved
    std::vector<double> phi_old;
    std::optional<thermal::Materials> mat_old;
    if (case_.thermal) {
      phi_old = state_.phi;
      mat_old.emplace(materials(phi_old));
    }
    if (dg_) {  // 2
      stage_ = "the concentration transport (phi)";
      const double tc = now();
      dg_->set_velocity(state_.flow.velocity);
      const auto r = concentration::advance_field(
          *dg_, dg_->inflow_flux(inflow_), state_.phi, dt,
          case_.solver.phi_limiter ? std::optional(concentration::Bounds{0, 1}) : std::nullopt);
      state_.fluid_lost += r.flux.out_except(mesh::Side::left);  // the inlet's inflow is Q, not lost
      st.concentration_substeps = r.n_substeps;
      st.concentration_substeps_cfl = r.n_substeps_cfl;
      st.limited_elements = r.n_limited;
      state_.totals.max_concentration_substeps =
          std::max(state_.totals.max_concentration_substeps, r.n_substeps);
      st.t_concentration = now() - tc;
    }
    stage_ = "the particle motion and injection";
    const double tp = now();
    particles::advance_positions(state_.particles, dt, grid_);  // 3
    state_.step = n + 1;
    state_.t = (n + 1) * dt;
    remove_departed();
    if (inject_every_ > 0 && (n + 1) % inject_every_ == 0 &&
        state_.t <= case_.particles.injection->until * (1 + 1e-9)) {  // 4
      const long skipped = state_.totals.skipped_injections;
      inject_set(state_.injection.n_sets + 1);
      st.skipped_injections = static_cast<int>(state_.totals.skipped_injections - skipped);
    }
    st.t_particles += now() - tp;
    if (case_.thermal) {  // 5
      stage_ = "the energy equation (theta)";
      const double tt = now();
      advance_theta(phi_old, *mat_old, st);
      st.t_thermal = now() - tt;
    }
    st.seconds = now() - t0;
    all.push_back(st);
    for (auto* o : observers) o->on_step(st);
  }
  stage_ = "the summary and the figures";
  for (auto* o : observers) o->on_finish(state_, all);
}

// ---- the energy equation (docs/method.md §7) ------------------------------------------------

void Simulation::setup_thermal() {
  const auto& th = *case_.thermal;
  state_.theta = thermal::initial_theta(grid_, state_.phi, th);
  energy_ = std::make_unique<thermal::EnergyOperator>(grid_);
  energy_->set_iterative(case_.solver.energy_cg);
  // θ of the fluid entering through a boundary: the melt at the inlet, a side's temperature, else
  // air.initial (docs/method.md §7)
  if (case_.filling) {
    std::array<double, 4> ext{th.air_initial, th.air_initial, th.air_initial, th.air_initial};
    ext[static_cast<int>(mesh::Side::left)] = 1;
    theta_inflow_ = concentration::side_inflow(ext);
  } else {
    const auto b = case_.boundaries;
    const double air = th.air_initial;
    theta_inflow_ = {[b, air](mesh::Side side, double s) {
      const stokes::SideBc* sides[4] = {&b.bottom, &b.right, &b.top, &b.left};
      const auto& segs = sides[static_cast<int>(side)]->segments;
      for (std::size_t k = 0; k < segs.size(); ++k)
        if (s < segs[k].to || k + 1 == segs.size())
          return segs[k].thermal.type == thermal::ThermalBcType::temperature ? segs[k].thermal.value : air;
      return air;
    }};
  }
  state_.initial_energy = thermal::capacity_integral(materials(state_.phi), state_.theta);
}

thermal::Materials Simulation::materials(std::span<const double> phi) const {
  return thermal::Materials(grid_, *case_.thermal, phi, &state_.particles);
}

thermal::WallCondition Simulation::wall_condition() const {
  using thermal::WallPoint;
  const auto& th = *case_.thermal;
  if (case_.filling) {
    const double d = case_.filling->buffer_length, half = 0.5 * grid_.hx();
    const bool dry_as_wet = th.dry_walls == thermal::DryWallsThermal::walls;
    const WallPoint wall =
        std::isinf(th.biot) ? WallPoint{WallPoint::dirichlet, 0.0} : WallPoint{WallPoint::robin, th.biot};
    const std::vector<char>* wetted = &state_.wetted;
    const mesh::Grid* g = &grid_;
    return [=](mesh::Side side, double s) -> WallPoint {
      if (side == mesh::Side::left) return {WallPoint::dirichlet, 1.0};
      if (side == mesh::Side::right) return {};
      if (s < d) return {WallPoint::dirichlet, 1.0};  // the buffer zone's walls
      if (dry_as_wet) return wall;
      const int I = std::clamp(static_cast<int>(std::lround(s / half)), 0, g->n_q2_cols() - 1);
      const int J = side == mesh::Side::bottom ? 0 : g->n_q2_rows() - 1;
      return (*wetted)[g->q2_node(I, J)] ? wall : WallPoint{};
    };
  }
  const auto b = case_.boundaries;
  return [b](mesh::Side side, double s) -> WallPoint {
    const stokes::SideBc* sides[4] = {&b.bottom, &b.right, &b.top, &b.left};
    const auto& segs = sides[static_cast<int>(side)]->segments;
    for (std::size_t k = 0; k < segs.size(); ++k)
      if (s < segs[k].to || k + 1 == segs.size())
        return segs[k].thermal.type == thermal::ThermalBcType::temperature
                   ? WallPoint{WallPoint::dirichlet, segs[k].thermal.value}
                   : WallPoint{};
    return {};
  };
}

concentration::DgAdvection& Simulation::theta_transport() {
  using F = concentration::DgAdvection::Form;
  if (dg_ && dg_->form() == F::mean_conservative) return *dg_;  // φ's, its velocity set this step
  if (!theta_dg_) theta_dg_ = std::make_unique<concentration::DgAdvection>(grid_, F::mean_conservative);
  theta_dg_->set_velocity(state_.flow.velocity);
  return *theta_dg_;
}

void Simulation::advance_theta(std::span<const double> phi_old, const thermal::Materials& mat_old,
                               StepStats&) {
  (void)phi_old;
  auto& op = theta_transport();
  const auto mat_new = materials(state_.phi);
  const auto r =
      thermal::advance_energy(op, op.inflow_flux(theta_inflow_), *energy_, mat_old, mat_new, wall_condition(),
                              *case_.thermal, dissipation_, state_.theta, case_.time.dt);
  state_.energy += r.budget;
}

double Simulation::energy_now() const {
  return case_.thermal ? thermal::capacity_integral(materials(state_.phi), state_.theta) : 0.0;
}

void Simulation::solve_steady(StepStats& st) {
  // η depends on θ through the shift and the frozen layer: iterate flow and θ until θ settles
  // (picard_tol)
  const auto& th = *case_.thermal;
  const int max_iter = th.shift.exponential || th.no_flow.enabled ? case_.solver.picard_max_iter : 1;
  for (int it = 1;; ++it) {
    solve_flow(st);
    auto& op = theta_transport();
    const auto mat = materials(state_.phi);
    std::vector<double> prev = state_.theta;
    state_.energy = thermal::solve_steady_energy(op, op.inflow_flux(theta_inflow_), *energy_, mat,
                                                 wall_condition(), th, dissipation_, state_.theta);
    if (max_iter == 1) return;
    double d2 = 0, n2 = 0;
    for (std::size_t k = 0; k < prev.size(); ++k)
      d2 += (state_.theta[k] - prev[k]) * (state_.theta[k] - prev[k]),
          n2 += state_.theta[k] * state_.theta[k];
    if (d2 <= case_.solver.picard_tol * case_.solver.picard_tol * n2) {
      solve_flow(st);  // the flow of the final θ
      return;
    }
    if (it >= max_iter)
      throw std::runtime_error(
          fmt::format("the steady flow and temperature did not converge together in {} iterations "
                      "(solver.picard_max_iter) "
                      "to solver.picard_tol = {:g}",
                      max_iter, case_.solver.picard_tol));
  }
}

}  // namespace moldfill::sim
