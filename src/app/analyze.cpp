#include "app/analyze.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "figures/analysis_figures.h"
#include "io/vtk.h"

namespace moldfill::app {

namespace {

namespace fs = std::filesystem;
using analysis::RunAnalysis;

std::string fmt_num(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : std::string("n/a"); }

void print_headline(const RunAnalysis& a) {
  if (!a.particles) {
    std::printf("%s (no particles)\n", a.label.c_str());
  } else {
    const auto& pf = *a.particles;
    std::printf("%s (analysis at t = %g%s)\n", a.label.c_str(), pf.analysis_time,
                a.data_warnings.empty() ? "" : "; the run's data are incomplete, see the warnings");
    for (const auto& e : pf.near_front_at) {
      if (e.value)
        std::printf("  first set within H behind the front at t = %g: %d of %d\n", e.t, e.value->n_near,
                    e.value->n_first_set);
    }
    const auto& w = pf.wall_order;
    std::printf(
        "  wall order (rank corr. of x with set; +1 = chronological from the gate): bottom %s, top %s, both "
        "%s; "
        "mean band width bottom %s, top %s\n",
        fmt_num(w.rank_corr_bottom).c_str(), fmt_num(w.rank_corr_top).c_str(),
        fmt_num(w.rank_corr_both).c_str(), fmt_num(w.mean_band_width_bottom).c_str(),
        fmt_num(w.mean_band_width_top).c_str());
    std::printf("  newer in the core (rank corr. of |y - H/2| with set): %s over %d sections (%d negative)\n",
                fmt_num(pf.core.mean_rank_corr).c_str(), pf.core.n_slices_used, pf.core.n_slices_negative);
    if (a.measures) {
      const auto& m = *a.measures;
      for (const auto& fc : m.first_contacts) {
        std::string sets;
        for (const auto& st : fc.per_set)
          if (st.n_events > 0)
            sets += fmt::format(" {}: {} at x {} t+{};", st.set, st.n_events, fmt_num(st.x_median),
                                fmt_num(st.t_median));
        std::printf(
            "  first wall contact (%s, gap %s %gR; from %s), by set (n, median x, median t after "
            "injection):%s\n",
            fc.level.c_str(), fc.level == "contact" ? "<" : "<=", fc.gap_over_radius,
            m.contacts_source.c_str(), sets.empty() ? " none" : sets.c_str());
      }
      for (const auto& o : m.deposit_overlap)
        std::printf("  P(set-k deposit downstream of set k+1), %s: mean %s\n", o.deposits.c_str(),
                    fmt_num(o.mean_p_downstream).c_str());
    }
  }
  if (a.shear) {
    const auto& s = a.shear->stats;
    std::printf("  shear rate at t = %g: mean %s, median %s, p99 %s\n", s.t, fmt_num(s.mean).c_str(),
                fmt_num(s.p50).c_str(), fmt_num(s.p99).c_str());
    if (a.has_particles()) {
      const auto& m = a.shear->low_shear;
      const auto& mh = a.shear->high_shear;
      auto distance = [](const analysis::RingMaxima& r) {
        return r.n_maxima ? fmt_num(r.mean_distance_to_diagonal) : std::string("n/a");
      };
      std::printf(
          "  gamma-dot maxima on r = 1.5R, mean distance to +-45/+-135 deg (uniform 22.5): low-shear "
          "regions %s deg (%d maxima, %d particles), sheared regions %s deg (%d maxima, %d particles)\n",
          distance(m).c_str(), m.n_maxima, m.n_particles_used, distance(mh).c_str(), mh.n_maxima,
          mh.n_particles_used);
      const auto& p = a.shear->low_shear_phase;
      const auto& ph = a.shear->high_shear_phase;
      std::printf(
          "  gamma-dot 4th-mode phase, mean distance to +-45/+-135 deg (chance 22.5), within 15 deg (chance "
          "33.3 %%): "
          "low-shear %s deg, %s (%d particles); sheared %s deg, %s (%d particles)\n",
          fmt_num(p.mean_distance_to_diagonal).c_str(), fmt_num(p.fraction_within_15).c_str(), p.n_particles,
          fmt_num(ph.mean_distance_to_diagonal).c_str(), fmt_num(ph.fraction_within_15).c_str(),
          ph.n_particles);
    }
  }
  if (a.thermal) {
    const auto& th = *a.thermal;
    std::printf(
        "  frozen layer (theta < %g): thickest %s at x = %g, t = %g; %zu of %d particles within R of it "
        "at t = %g\n",
        th.no_flow_temperature, fmt_num(th.max_thickness).c_str(), th.max_thickness_x, th.max_thickness_t,
        th.in_contact.size(), th.n_particles, th.contact_t);
    const auto& w = th.wall_order_skin;
    std::printf(
        "  against the skin: wall order bottom %s, top %s; arrivals %d (to the wall %d), a median %s "
        "earlier\n",
        fmt_num(w.rank_corr_bottom).c_str(), fmt_num(w.rank_corr_top).c_str(), th.n_arrivals_skin,
        th.n_arrivals_wall, fmt_num(th.median_arrival_shift).c_str());
  }
}

bool has_output_at(const rundata::RunData& d, double t) {
  return std::any_of(d.particles.begin(), d.particles.end(),
                     [&](const rundata::ParticleRow& p) { return rundata::same_time(p.t, t); });
}

}  // namespace

std::string summary_crc32(const std::string& run_dir) {
  std::error_code ec;
  const fs::path f = fs::path(run_dir) / "summary.json";
  if (!fs::is_regular_file(f, ec)) return "";
  const std::string text = io::read_file(f.string());
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(text.data()),
                          static_cast<uInt>(text.size()));
  return fmt::format("{:08x}", static_cast<unsigned long>(crc));
}

int analyze_command(const std::string& outdir, const std::optional<std::string>& compare,
                    const analysis::Options& opt) {
  std::vector<rundata::RunData> runs;
  std::vector<std::string> dirs = {outdir};
  runs.push_back(rundata::load_run(outdir));
  if (compare) runs.push_back(rundata::load_run(*compare)), dirs.push_back(*compare);
  for (const auto& r : runs) rundata::print_warnings(r);
  if (runs[0].particles.empty())
    throw std::invalid_argument("analyze: '" + outdir +
                                "' has no particles (particles.csv missing or empty): the analysis is of "
                                "particle-laden filling runs (a neat run can be the --compare run)");
  std::vector<RunAnalysis> results;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    analysis::Options o = opt;
    // the other run may end earlier: analyse it at the same time if it has that output
    if (k > 0 && opt.at && !has_output_at(runs[k], *opt.at)) o.at.reset();
    if (k > 0 && opt.profile_x.empty())  // the same cross-sections in both runs
      for (const auto& p : results[0].particles->profiles) o.profile_x.push_back(p.x);
    results.push_back(analysis::analyze(runs[k], o));
    if (results.back().measures)
      for (const auto& w : results.back().measures->warnings)
        std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  // the same particles in both runs (same seed, same injection pattern): paired by id and first row
  if (results.size() > 1 && results[0].particles && results[1].particles &&
      has_output_at(runs[1], results[0].particles->analysis_time))
    results[0].paired = analysis::paired_displacement(runs[0], runs[1], results[0].particles->analysis_time);
  nlohmann::json out = analysis::analysis_json(results, dirs);
  out["analysis_options"] = analysis::options_json(opt);
  if (const std::string crc = summary_crc32(outdir); !crc.empty()) out["summary_crc32"] = crc;
  const fs::path dir(opt.write_to.empty() ? outdir : opt.write_to);
  fs::create_directories(dir);
  io::write_file_atomically((dir / "analysis.json").string(), out.dump(2) + "\n");
  analysis::write_wall_arrivals_csv((dir / "wall_arrivals.csv").string(), analysis::wall_arrivals(runs[0]));
  std::vector<std::string> written = {(dir / "analysis.json").string(), (dir / "wall_arrivals.csv").string()};
  const auto figs = figures::draw_analysis_figures((dir / "figures").string(), runs, results);
  written.insert(written.end(), figs.begin(), figs.end());
  for (const auto& r : results) print_headline(r);
  if (results.size() > 1 && results[0].shear && results[1].shear && results[1].shear->stats.mean > 0)
    std::printf("  shear rate mean / compare's: %.3g\n",
                results[0].shear->stats.mean / results[1].shear->stats.mean);
  for (const auto& w : written) std::printf("%s\n", w.c_str());
  return 0;
}

}  // namespace moldfill::app
