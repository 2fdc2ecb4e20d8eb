// analysis.json and wall_arrivals.csv from the typed results of analyze().
#include <fmt/format.h>

#include <cmath>

#include "analysis/analysis.h"
#include "io/vtk.h"

namespace moldfill::analysis {

namespace {

using nlohmann::json;

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

json definitions() {
  return {{"near_front", "first-set particle with x >= front_x_center(t) - H"},
          {"near_wall",
           "particle centre within one diameter (2R) of the wall (wall order: past the buffer zone, x >= d)"},
          {"wall_order",
           "Spearman rank correlation of x against set number over near-wall particles "
           "(-1: older sets further from the gate)"},
          {"band", "x from the 10th to the 90th percentile of one set's near-wall particles"},
          {"newer_in_core",
           "Spearman correlation of |y - H/2| against set number per cross-section, "
           "count-weighted mean (negative: newer sets nearer the centre line)"},
          {"shear_rate", "nodal shear rate over fluid (phi >= 0.5), outside particles, x >= buffer length"},
          {"core", "|y - H/2| < H/4 (n_near_front_core: near the front and in the core)"},
          {"first_wall_contacts",
           "per particle, the first step with its gap to a wall (y - R or H - y - R) below the level: "
           "contact gap < c R (c the lubrication cutoff, 0.5 without lubrication), near gap <= R; past "
           "the buffer zone (x >= d), the earliest of both walls; particles near a wall at injection left "
           "out; t after the set's injection"},
          {"deposit_overlap",
           "for consecutive sets k, k+1: P(set-k deposit x > set-(k+1) deposit x) + P(equal)/2 over all "
           "pairs (0: set k entirely nearer the gate, 0.5: one distribution)"},
          {"ring_phase",
           "phase theta0 in [0, 90) deg of the 4th Fourier mode of the shear rate on the ring r = 1.5R "
           "(72 samples, background a + b cos + c sin removed by least squares); distance |theta0 - 45|"},
          {"maxima_angles",
           "local maxima of the shear rate on the ring r = 1.5R around particles in low-shear "
           "regions (mean on r = 3R below the fluid median), degrees from +x"}};
}

void add_particle_findings(json& j, const ParticleFindings& pf) {
  const double t = pf.analysis_time;
  j["analysis_time"] = t;
  j["last_output_time"] = pf.last_output_time;
  json nfj = json::array();
  for (const auto& at : pf.near_front_at) {
    json e = {{"t", at.t}};
    if (!at.value) {
      e["reached"] = false;
    } else {
      e["reached"] = true;
      e["front_x_center"] = at.value->front_x_center;
      e["n_first_set"] = at.value->n_first_set;
      e["n_near_front"] = at.value->n_near;
      e["fraction"] = at.value->fraction;
      e["n_near_front_core"] = at.value->n_near_core;
      e["fraction_core"] = at.value->fraction_core;
    }
    nfj.push_back(e);
  }
  json series = json::array();
  for (const auto& n : pf.near_front) series.push_back({n.t, n.n_near, n.n_first_set});
  j["first_set_near_front"] = {{"at", nfj}, {"series_t_near_total", series}};

  const WallOrder& w = pf.wall_order;
  json bands = json::array();
  for (const auto& b : w.bands)
    bands.push_back({{"set", b.set},
                     {"wall", b.wall},
                     {"n", b.n},
                     {"x_min", b.x_min},
                     {"x_p10", b.x_p10},
                     {"x_median", b.x_median},
                     {"x_p90", b.x_p90},
                     {"x_max", b.x_max},
                     {"width", b.width()}});
  j["wall_order"] = {{"t", t},
                     {"n_near_wall", {{"bottom", w.n_bottom}, {"top", w.n_top}}},
                     {"rank_correlation",
                      {{"bottom", num_or_null(w.rank_corr_bottom)},
                       {"top", num_or_null(w.rank_corr_top)},
                       {"both", num_or_null(w.rank_corr_both)}}},
                     {"discordant_pair_fraction", num_or_null(w.discordant_pairs)},
                     {"n_left_out_started_near_wall", w.n_started_near_wall},
                     {"mean_band_width",
                      {{"bottom", num_or_null(w.mean_band_width_bottom)},
                       {"top", num_or_null(w.mean_band_width_top)},
                       {"note", "sets with at least 3 near-wall particles"}}},
                     {"bands", bands}};

  const CoreOrder& c = pf.core;
  json slices = json::array();
  for (const auto& s : c.slices)
    slices.push_back(
        {{"x0", s.x0}, {"x1", s.x1}, {"n", s.n}, {"rank_correlation", num_or_null(s.rank_corr)}});
  j["newer_in_core"] = {{"t", t},
                        {"slice_width", pf.slice_width},
                        {"mean_rank_correlation", num_or_null(c.mean_rank_corr)},
                        {"n_slices_used", c.n_slices_used},
                        {"n_slices_negative", c.n_slices_negative},
                        {"slices", slices}};

  json profiles = json::array();
  for (const auto& p : pf.profiles)
    profiles.push_back({{"x", p.x},
                        {"window", p.window},
                        {"n_particles", p.n_particles},
                        {"y", p.y},
                        {"area_fraction", p.area_fraction}});
  j["concentration_profiles"] = {{"t", t}, {"profiles", profiles}};

  json per_set = json::array();
  for (const auto& s : pf.arrivals.per_set)
    per_set.push_back({{"set", s.set},
                       {"n_particles", s.n_particles},
                       {"n_arrived", s.n_arrived},
                       {"n_started_near_wall", s.n_started_near_wall},
                       {"median_time_after_injection", num_or_null(s.median_time_after_injection)},
                       {"first_time_after_injection", num_or_null(s.first_time_after_injection)},
                       {"median_x", num_or_null(s.median_x)}});
  j["wall_arrivals"] = {{"up_to_t", pf.arrivals.up_to_t},
                        {"n_events", pf.arrivals.n_events},
                        {"per_set", per_set},
                        {"events_file", "wall_arrivals.csv"}};
}

json measures_json(const Measures& m) {
  json fcs = json::object();
  for (const auto& fc : m.first_contacts) {
    json per_set = json::array();
    for (const auto& s : fc.per_set)
      per_set.push_back({{"set", s.set},
                         {"n_particles", s.n_particles},
                         {"n_events", s.n_events},
                         {"n_left_out_started_near_wall", s.n_left_out_started_near_wall},
                         {"x_mean", num_or_null(s.x_mean)},
                         {"x_median", num_or_null(s.x_median)},
                         {"x_min", num_or_null(s.x_min)},
                         {"x_max", num_or_null(s.x_max)},
                         {"t_after_injection_mean", num_or_null(s.t_mean)},
                         {"t_after_injection_median", num_or_null(s.t_median)},
                         {"t_after_injection_min", num_or_null(s.t_min)}});
    fcs[fc.level] = {
        {"gap_over_radius", fc.gap_over_radius}, {"n_events", fc.events.size()}, {"per_set", per_set}};
  }
  json overlaps = json::object();
  for (const auto& o : m.deposit_overlap) {
    json pairs = json::array();
    for (const auto& p : o.pairs)
      pairs.push_back({{"set", p.set},
                       {"next_set", p.set + 1},
                       {"n", p.n},
                       {"n_next", p.n_next},
                       {"p_downstream", num_or_null(p.p_downstream)}});
    overlaps[o.deposits] = {{"pairs", pairs}, {"mean_p_downstream", num_or_null(o.mean_p_downstream)}};
  }
  json cumulative = json::object();
  for (const auto& c : m.cumulative_arrivals) {
    json per_set = json::array();
    for (std::size_t k = 0; k < c.sets.size(); ++k)
      per_set.push_back({{"set", c.sets[k]}, {"n", c.n_by_set[k]}});
    cumulative[c.level] = {{"t", c.t}, {"total", c.n_total}, {"per_set", per_set}};
  }
  json out = {{"source", m.contacts_source},
              {"time_resolution", m.contacts_resolution},
              {"first_wall_contacts", fcs},
              {"deposit_overlap", overlaps},
              {"cumulative_wall_arrivals", cumulative}};
  if (!m.warnings.empty()) out["warnings"] = m.warnings;
  return out;
}

json phase_json(const RingPhase& p) {
  return {{"n_particles", p.n_particles},
          {"mean_distance_to_diagonal_deg", num_or_null(p.mean_distance_to_diagonal)},
          {"fraction_within_15deg_of_diagonal", num_or_null(p.fraction_within_15)},
          {"chance",
           {{"mean_distance_deg", p.chance_mean_distance},
            {"fraction_within_15deg", p.chance_fraction_within_15},
            {"sampling", "theta0 continuous"}}},
          {"mean_mode_phase_deg", num_or_null(p.mean_mode_phase)},
          {"mean_mode_distance_to_diagonal_deg", num_or_null(p.mean_mode_distance_to_diagonal)},
          {"resultant_length", num_or_null(p.resultant_length)},
          {"rayleigh_p", num_or_null(p.rayleigh_p)},
          {"mean_relative_amplitude", num_or_null(p.mean_relative_amplitude)}};
}

json maxima_json(const RingMaxima& rm, bool low) {
  return json{
      {"selection", low ? "3R-ring mean below the fluid median" : "3R-ring mean at or above the median"},
      {"n_particles_used", rm.n_particles_used},
      {"n_maxima", rm.n_maxima},
      {"ring_radius", rm.ring_radius},
      {"mean_distance_to_diagonal_deg", rm.n_maxima ? json(rm.mean_distance_to_diagonal) : json()},
      {"fraction_within_15deg_of_diagonal", rm.n_maxima ? json(rm.fraction_within_15) : json()},
      {"uniform_expectation", {{"mean_distance_deg", 22.5}, {"fraction_within_15deg", 1.0 / 3.0}}},
      // the chance level of the angles as sampled (every 5 degrees): 7 of 18 within 15 degrees
      {"chance_for_5deg_sampling",
       {{"mean_distance_deg", chance_mean_distance_to_diagonal(5)},
        {"fraction_within_15deg", chance_within_of_diagonal(5, 15)}}},
      {"angle_histogram_10deg", rm.angle_histogram_10deg()}};
}

}  // namespace

json paired_json(const PairedDisplacement& p) {
  json per_set = json::array();
  for (const auto& s : p.per_set)
    per_set.push_back({{"set", s.set},
                       {"n", s.n},
                       {"dx_mean", s.dx_mean},
                       {"dy_mean", s.dy_mean},
                       {"distance_mean", s.distance_mean},
                       {"d_centre_distance_mean", s.d_centre_distance_mean}});
  return {{"t", p.t},
          {"pairing",
           "by (set, slot in the injection pattern): the same first row (set, time, x, y) in both runs, "
           "whatever the ids (a skipped injection shifts later ids)"},
          {"n_paired", p.n_paired},
          {"n_only_one_run", p.n_only_one_run},
          {"n_id_shifted", p.n_id_shifted},
          {"n_first_row_not_at_injection", p.n_first_row_not_at_injection},
          {"dx_mean", num_or_null(p.dx_mean)},
          {"dx_median", num_or_null(p.dx_median)},
          {"dy_mean", num_or_null(p.dy_mean)},
          {"distance_mean", num_or_null(p.distance_mean)},
          {"distance_rms", num_or_null(p.distance_rms)},
          {"d_centre_distance_mean", num_or_null(p.d_centre_distance_mean)},
          {"per_set", per_set}};
}

json to_json(const RunAnalysis& a) {
  json j;
  j["case_name"] = a.case_name;
  j["label"] = a.label;
  j["has_particles"] = a.has_particles();
  j["particle_radius"] = a.particle_radius;
  j["definitions"] = definitions();
  if (!a.data_warnings.empty()) j["data_warnings"] = a.data_warnings;  // the data were incomplete
  if (a.particles) add_particle_findings(j, *a.particles);
  if (a.measures) j["threshold_free"] = measures_json(*a.measures);
  if (a.thermal) j["frozen_layer"] = thermal_json(*a.thermal);
  if (a.shear) {
    const ShearStats& st = a.shear->stats;
    j["shear_rate"] = {{"t", st.t},
                       {"n_points", st.n_points},
                       {"mean", st.mean},
                       {"p10", st.p10},
                       {"p50", st.p50},
                       {"p90", st.p90},
                       {"p99", st.p99},
                       {"max", st.max},
                       {"histogram", {{"log10_edges", st.log10_edges}, {"fraction", st.fraction}}},
                       {"maxima_around_particles", maxima_json(a.shear->low_shear, true)},
                       {"maxima_around_particles_high_shear", maxima_json(a.shear->high_shear, false)},
                       {"ring_phase", phase_json(a.shear->low_shear_phase)},
                       {"ring_phase_high_shear", phase_json(a.shear->high_shear_phase)}};
  }
  return j;
}

json options_json(const Options& opt) {
  return {{"at", opt.at ? json(*opt.at) : json()},
          {"front_times", opt.front_times},
          {"profile_x", opt.profile_x},
          {"profile_window", opt.profile_window},
          {"profile_bins", opt.profile_bins},
          {"slice_width", opt.slice_width}};
}

json analysis_json(const std::vector<RunAnalysis>& runs, const std::vector<std::string>& dirs) {
  json out = to_json(runs.at(0));
  out["run"] = dirs.at(0);
  if (runs.size() > 1) {
    json c = to_json(runs[1]);
    c["run"] = dirs.at(1);
    out["compare"] = c;
    if (runs[0].shear && runs[1].shear) {
      const double a = runs[0].shear->stats.mean, b = runs[1].shear->stats.mean;
      const double ma = runs[0].shear->stats.p50, mb = runs[1].shear->stats.p50;
      out["shear_rate_ratio_to_compare"] = {{"mean", b > 0 ? json(a / b) : json()},
                                            {"median", mb > 0 ? json(ma / mb) : json()}};
    }
    if (runs[0].paired) out["paired_displacement_to_compare"] = paired_json(*runs[0].paired);
  }
  return out;
}

json thermal_json(const ThermalFindings& f) {
  json stations = json::array();
  for (const auto& s : f.stations) {
    json b = json::array(), t = json::array();
    for (std::size_t k = 0; k < s.t.size(); ++k)
      b.push_back(num_or_null(s.bottom[k])), t.push_back(num_or_null(s.top[k]));
    stations.push_back({{"x", s.x}, {"t", s.t}, {"bottom", b}, {"top", t}});
  }
  json contacts = json::array();
  for (const auto& c : f.in_contact)
    contacts.push_back({{"id", c.id},
                        {"set", c.set},
                        {"x", c.x},
                        {"y", c.y},
                        {"wall", c.wall},
                        {"skin", c.skin},
                        {"gap", c.gap}});
  const WallOrder& w = f.wall_order_skin;
  json per_set = json::array();
  for (const auto& s : f.arrivals_skin.per_set)
    per_set.push_back({{"set", s.set},
                       {"n_particles", s.n_particles},
                       {"n_arrived", s.n_arrived},
                       {"median_time_after_injection", num_or_null(s.median_time_after_injection)},
                       {"median_x", num_or_null(s.median_x)}});
  return {{"no_flow_temperature", f.no_flow_temperature},
          {"thickness_along_the_mold", stations},
          {"max_thickness", {{"value", f.max_thickness}, {"t", f.max_thickness_t}, {"x", f.max_thickness_x}}},
          {"particles_against_the_skin",
           {{"t", f.contact_t},
            {"n_particles", f.n_particles},
            {"n_in_contact", f.in_contact.size()},
            {"gap_below", "R"},
            {"particles", contacts}}},
          {"against_the_skin",
           {{"definition",
             "the wall findings with the distance to the skin's edge in place of the distance "
             "to the wall (near: within D of the edge)"},
            {"wall_order",
             {{"t", w.t},
              {"n_bottom", w.n_bottom},
              {"n_top", w.n_top},
              {"rank_corr",
               {{"bottom", num_or_null(w.rank_corr_bottom)},
                {"top", num_or_null(w.rank_corr_top)},
                {"both", num_or_null(w.rank_corr_both)}}},
              {"discordant_pairs", num_or_null(w.discordant_pairs)}}},
            {"wall_arrivals",
             {{"up_to_t", f.arrivals_skin.up_to_t},
              {"n_to_the_wall", f.n_arrivals_wall},
              {"n_to_the_skin", f.n_arrivals_skin},
              {"median_time_earlier_than_to_the_wall", num_or_null(f.median_arrival_shift)},
              {"per_set", per_set}}}}}};
}

void write_wall_arrivals_csv(const std::string& path, const std::vector<Arrival>& arr) {
  std::string text = "id,set,t_first,t,x,y,wall,started_near_wall\n";
  for (const auto& a : arr)
    text += fmt::format("{},{},{},{},{:.10g},{:.10g},{},{}\n", a.id, a.set, a.t_first, a.t, a.x, a.y, a.wall,
                        a.started_near_wall ? 1 : 0);
  io::write_file_atomically(path, text);
}

}  // namespace moldfill::analysis
