#include "io/output_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fe/Elements.h"
#include "io/front_contour.h"
#include "io/last_state.h"
#include "io/particles_output.h"
#include "rheology/Viscosity.h"
#include "stokes/Solution.h"
#include "thermal/energy.h"

namespace moldfill::io {

namespace fs = std::filesystem;

PointSample sample_point(const sim::Case& c, const mesh::Grid& grid, const sim::State& s, double x,
                         double y) {
  if (s.flow.velocity.size() != 2 * static_cast<std::size_t>(grid.n_q2_nodes()))
    throw std::invalid_argument("probe output: velocity has " + std::to_string(s.flow.velocity.size()) +
                                " values, the grid needs 2 × " + std::to_string(grid.n_q2_nodes()));
  const auto loc = grid.locate(x, y);
  // The elements whose closed rectangle holds the point, with the point's reference coordinate.
  constexpr double tol = 1e-9;
  struct Along {
    int n = 0;
    int index[2];
    double ref[2];
  };
  auto neighbours = [&](int k, double r, int n_k, bool periodic) {
    Along a;
    if (std::abs(r + 1) < tol) {
      a.index[a.n] = k, a.ref[a.n++] = -1;
      if (k > 0 || periodic) a.index[a.n] = (k + n_k - 1) % n_k, a.ref[a.n++] = 1;
    } else if (std::abs(r - 1) < tol) {
      a.index[a.n] = k, a.ref[a.n++] = 1;
      if (k < n_k - 1 || periodic) a.index[a.n] = (k + 1) % n_k, a.ref[a.n++] = -1;
    } else {
      a.index[a.n] = k, a.ref[a.n++] = r;
    }
    return a;
  };
  const Along ax = neighbours(loc.i, loc.xi, grid.nx(), grid.periodic_x());
  const Along ay = neighbours(loc.j, loc.eta, grid.ny(), false);

  const auto at = stokes::evaluate(grid, s.flow, loc.i, loc.j, loc.xi, loc.eta);
  PointSample r;
  r.u = at.u;
  r.v = at.v;
  r.p = r.phi = r.shear_rate = r.viscosity = r.temperature = 0;
  const bool has_phi = !s.phi.empty(), has_theta = !s.theta.empty();
  const thermal::ThermalSpec* thermal_spec = c.thermal && has_theta ? &*c.thermal : nullptr;
  for (int a = 0; a < ax.n; ++a)
    for (int b = 0; b < ay.n; ++b) {
      const int i = ax.index[a], j = ay.index[b];
      const double xi = ax.ref[a], eta = ay.ref[b];
      const auto pv = stokes::evaluate(grid, s.flow, i, j, xi, eta);
      double phi = 1;
      if (has_phi) {
        const int e = grid.element(i, j);
        const auto N = fe::Q1::values(xi, eta);
        phi = 0;
        for (int k = 0; k < 4; ++k) phi += N[k] * s.phi[4 * e + k];
      }
      double theta = 1;
      if (has_theta) {
        const int e = grid.element(i, j);
        const auto N = fe::Q1::values(xi, eta);
        theta = 0;
        for (int k = 0; k < 4; ++k) theta += N[k] * s.theta[4 * e + k];
      }
      const double g = pv.shear_rate();
      r.p += pv.p;
      r.phi += phi;
      r.shear_rate += g;
      r.temperature += theta;
      r.viscosity += rheology::mixture_viscosity(thermal::melt_viscosity(c.fluid, g, theta, thermal_spec),
                                                 c.air_viscosity, phi);
    }
  const double w = 1.0 / (ax.n * ay.n);
  r.p *= w;
  r.phi *= w;
  r.shear_rate *= w;
  r.viscosity *= w;
  r.temperature *= w;
  return r;
}

std::vector<ProbePoint> probe_points(const sim::OutputSpec& out) {
  std::vector<ProbePoint> r;
  for (std::size_t k = 0; k < out.probes.size(); ++k)
    r.push_back({fmt::format("p{}", k), out.probes[k][0], out.probes[k][1]});
  for (std::size_t k = 0; k < out.lines.size(); ++k) {
    const auto& line = out.lines[k];
    for (int m = 0; m < line.n; ++m) {
      const double s = line.n > 1 ? static_cast<double>(m) / (line.n - 1) : 0.0;
      const double x = m == line.n - 1 ? line.to[0] : line.from[0] + s * (line.to[0] - line.from[0]);
      const double y = m == line.n - 1 ? line.to[1] : line.from[1] + s * (line.to[1] - line.from[1]);
      r.push_back({fmt::format("l{}:{}", k, m), x, y});
    }
  }
  return r;
}

namespace {
std::vector<std::string> split_columns(const char* columns) {
  std::vector<std::string> r(1);
  for (const char* p = columns; *p; ++p) {
    if (*p == ',')
      r.emplace_back();
    else
      r.back() += *p;
  }
  return r;
}
/// The columns of a table, with `temperature` at the end in thermal runs.
std::vector<std::string> columns_of(const char* columns, bool thermal) {
  auto r = split_columns(columns);
  if (thermal) r.emplace_back(OutputWriter::temperature_column);
  return r;
}
std::string created(std::string dir) {
  fs::create_directories(dir);
  return dir;
}
/// The contact fraction c of wall_contacts.csv's contact level: the lubrication cutoff (its default
/// when lubrication is off).
double contact_fraction(const sim::Case& c) {
  return c.particles.lubrication.enabled ? c.particles.lubrication.cutoff : stokes::LubricationSpec{}.cutoff;
}
/// A restart: the events wall_contacts.csv already holds (rows kept before the checkpoint time).
void mark_recorded_contacts(const std::string& path, particles::FirstWallContacts& d) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::string f[6];
    int n = 0;
    while (n < 6 && std::getline(is, f[n], ',')) ++n;
    if (n < 6) continue;
    try {
      d.mark(std::stoi(f[2]), f[4] == "top" ? particles::Wall::top : particles::Wall::bottom,
             f[5] == "near" ? particles::ContactLevel::near : particles::ContactLevel::contact);
    } catch (const std::exception&) {
      // a torn row: drop_csv_rows_from removed those
    }
  }
}
/// The rows of log.csv (log_columns) as step statistics without a stage breakdown.
std::vector<sim::StepStats> read_log_steps(const std::string& path) {
  std::vector<sim::StepStats> r;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::string f[10];
    int n = 0;
    while (n < 10 && std::getline(is, f[n], ',')) ++n;
    if (n < 10) continue;
    try {
      sim::StepStats st;
      st.step = std::stoi(f[0]);
      st.t = std::stod(f[1]);
      st.seconds = std::stod(f[2]);
      st.picard_iterations = std::stoi(f[3]);
      st.n_particles = std::stoi(f[4]);
      st.overlaps = std::stoi(f[5]);
      st.wall_penetrations = std::stoi(f[6]);
      st.points_outside = std::stoi(f[7]);
      st.dropped_points = std::stoi(f[8]);
      st.skipped_injections = std::stoi(f[9]);
      st.stages_timed = false;
      r.push_back(st);
    } catch (const std::exception&) {
      // a torn last line of a killed run: the restart redoes that step
    }
  }
  return r;
}
}  // namespace

OutputWriter::OutputWriter(const sim::Case& c, const mesh::Grid& grid, std::string outdir,
                           nlohmann::json resolved_case, bool append)
    : case_(c),
      grid_(grid),
      outdir_(created(std::move(outdir))),
      probes_(probe_points(c.output)),
      probes_csv_((fs::path(outdir_) / "probes.csv").string(),
                  columns_of(probe_columns, c.thermal.has_value()), append),
      log_csv_((fs::path(outdir_) / "log.csv").string(), split_columns(log_columns), append),
      front_csv_((fs::path(outdir_) / "front.csv").string(), split_columns(front_columns), append),
      fields_pvd_((fs::path(outdir_) / "fields.pvd").string(), append),
      started_(std::chrono::steady_clock::now()),
      append_(append),
      particles_csv_((fs::path(outdir_) / "particles.csv").string(),
                     columns_of(particle_columns, c.thermal.has_value()), append),
      particles_pvd_((fs::path(outdir_) / "particles.pvd").string(), append),
      wall_contacts_(contact_fraction(c)) {
  const std::string contacts_path = (fs::path(outdir_) / "wall_contacts.csv").string();
  if (!append || fs::exists(contacts_path)) {
    if (append) mark_recorded_contacts(contacts_path, wall_contacts_);
    wall_contacts_csv_.emplace(contacts_path, split_columns(wall_contact_columns), append);
  }
  summary_.case_name = c.name;
  summary_.resolved_case = std::move(resolved_case);
  if (append) previous_steps_ = read_log_steps((fs::path(outdir_) / "log.csv").string());
  if (c.output.fields) fs::create_directories(fs::path(outdir_) / "fields");
  if (c.thermal)
    frozen_csv_.emplace((fs::path(outdir_) / "frozen.csv").string(), split_columns(frozen_columns), append);
}

void OutputWriter::on_solve(const sim::State& s) {
  if (!wall_contacts_csv_) return;
  const auto events = wall_contacts_.update(s.particles, grid_.height());
  for (const auto& e : events)
    wall_contacts_csv_->row({s.t, s.step, e.id, e.set, particles::wall_name(e.wall),
                             particles::contact_level_name(e.level), e.threshold, e.x, e.y, e.gap});
  if (!events.empty()) wall_contacts_csv_->flush();
}

void OutputWriter::on_output(const sim::State& s) {
  for (const auto& pr : probes_) {
    const PointSample v = sample_point(case_, grid_, s, pr.x, pr.y);
    if (case_.thermal)
      probes_csv_.row(
          {s.t, pr.name, pr.x, pr.y, v.u, v.v, v.p, v.phi, v.shear_rate, v.viscosity, v.temperature});
    else
      probes_csv_.row({s.t, pr.name, pr.x, pr.y, v.u, v.v, v.p, v.phi, v.shear_rate, v.viscosity});
  }
  probes_csv_.flush();
  front_csv_.row({s.t, s.front.fluid_volume, s.front.front_x_center, s.front.front_x_wall});
  front_csv_.flush();
  if (frozen_csv_) {
    for (const auto& r : s.stations)
      frozen_csv_->row({s.t, r.x, r.frozen_bottom, r.frozen_top, r.bulk_temperature, r.wall_heat_flux_bottom,
                        r.wall_heat_flux_top});
    frozen_csv_->flush();
  }
  log_csv_.flush();
  if (case_.output.fields) {
    char name[48];
    std::snprintf(name, sizeof name, "fields_%06d.vtu", s.step);
    const std::string rel = std::string("fields/") + name;
    write_fields_vtu((fs::path(outdir_) / rel).string(), case_, grid_, s);
    fields_pvd_.add(s.t, rel);
  }
  write_particles_and_figure_data(s);
}

void OutputWriter::on_step(const sim::StepStats& st) {
  log_csv_.row({st.step, st.t, st.seconds, st.picard_iterations, st.n_particles, st.overlaps,
                st.wall_penetrations, st.points_outside, st.dropped_points, st.skipped_injections});
  log_csv_.flush();  // one small write per step: the log is current if the run dies
}

void OutputWriter::on_finish(const sim::State& s, const std::vector<sim::StepStats>& steps) {
  probes_csv_.flush();
  log_csv_.flush();
  // a restarted run is summarised whole: its earlier steps come back from log.csv (no stage
  // breakdown there), and their step seconds are added to this process's wall time
  std::vector<sim::StepStats> all = previous_steps_;
  all.insert(all.end(), steps.begin(), steps.end());
  // the caller's total of skipped injections counts the sets injected before the first step
  // (t = 0), which no step's statistics hold
  const long skipped_total = summary_.skipped_injections;
  summarize_steps(summary_, all);
  summary_.skipped_injections = std::max(summary_.skipped_injections, skipped_total);
  summary_.simulated_time = s.t;
  double earlier = 0;
  for (const auto& st : previous_steps_) earlier += st.seconds;
  if (append_) summary_.resumed_at_step = previous_steps_.empty() ? 0 : previous_steps_.back().step + 1;
  if (!summary_.wall_time)
    summary_.wall_time =
        earlier + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  write_summary((fs::path(outdir_) / "summary.json").string(), summary_);
  particles_csv_.flush();
  if (wall_contacts_csv_) wall_contacts_csv_->flush();
  if (contours_csv_) contours_csv_->flush();
}

// --- particles and figures -------------------------------------------------------------------

void OutputWriter::write_particles_and_figure_data(const sim::State& s) {
  if (case_.thermal) {
    std::vector<double> temperature(s.particles.size());
    for (int i = 0; i < s.particles.size(); ++i)
      temperature[i] =
          thermal::disk_mean(grid_, s.theta, s.particles.x[i], s.particles.y[i], s.particles.radius[i]);
    write_particle_rows(particles_csv_, s.t, s.particles, &temperature);
  } else {
    write_particle_rows(particles_csv_, s.t, s.particles);
  }
  particles_csv_.flush();
  if (case_.output.fields && (case_.particles.given || s.particles.size() > 0)) {
    char name[48];
    std::snprintf(name, sizeof name, "particles_%06d.vtp", s.step);
    const std::string rel = std::string("particles/") + name;
    fs::create_directories(fs::path(outdir_) / "particles");
    write_particles_vtp((fs::path(outdir_) / rel).string(), case_.name, s.t, s.step, s.particles);
    particles_pvd_.add(s.t, rel);
  }
  if (s.flow.velocity.size() != 2 * static_cast<std::size_t>(grid_.n_q2_nodes())) return;  // nothing solved
  const fs::path figdir = fs::path(outdir_) / "figures";
  fs::create_directories(figdir);
  const NodalFields f = nodal_fields(case_, grid_, s);
  if (!contours_csv_) {
    const std::string path = (figdir / "front_contours.csv").string();
    // a restart redoes the outputs from its time on
    if (append_) drop_csv_rows_from(path, 0, s.t - 1e-9 * std::max(1.0, std::abs(s.t)));
    contours_csv_.emplace(path, std::vector<std::string>{"t", "x0", "y0", "x1", "y1"}, append_);
  }
  if (!f.phi.empty()) {
    const std::vector<double> ys(grid_.q2_row_ys().begin(), grid_.q2_row_ys().end());
    for (const auto& sg : grid_.graded()
                              ? level_contour(f.phi, f.n_cols, 0.5 * grid_.hx(), ys)
                              : level_contour(f.phi, f.n_cols, f.n_rows, 0.5 * grid_.hx(), 0.5 * grid_.hy(0)))
      contours_csv_->row({s.t, sg.x0, sg.y0, sg.x1, sg.y1});
  }
  contours_csv_->flush();
  if (!case_.output.figures) return;  // last_state.bin is the figures' data only
  const double U = case_.filling ? case_.filling->inlet_velocity : 0.0;
  write_field_snapshot((figdir / "last_state.bin").string(),
                       field_snapshot(f, s.t, s.step, grid_.length(), grid_.height(), U, s.particles));
}

}  // namespace moldfill::io
