#include "rundata/RunData.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/vtk.h"
#include "rheology/Viscosity.h"

namespace moldfill::rundata {

namespace fs = std::filesystem;

namespace {

double number_at(const nlohmann::json& j, std::initializer_list<const char*> path, double fallback) {
  const nlohmann::json* p = &j;
  for (const char* key : path) {
    if (!p->is_object() || !p->contains(key)) return fallback;
    p = &(*p)[key];
  }
  return p->is_number() ? p->get<double>() : fallback;
}

}  // namespace

RunInfo run_info(const sim::Case& c) {
  RunInfo r;
  r.name = c.name;
  r.label = c.name + " (" + std::string(rheology::model_name(c.fluid)) + ")";
  r.length = c.length;
  r.height = c.height;
  r.filling = c.filling.has_value();
  if (c.filling) {
    r.inlet_velocity = c.filling->inlet_velocity;
    r.buffer_length = c.filling->buffer_length;
  }
  if (c.particles.injection) r.injection_interval = c.particles.injection->interval;
  r.particle_radius = c.particles.radius;
  r.contact_fraction = c.particles.lubrication.enabled ? c.particles.lubrication.cutoff : 0.5;
  r.dt = c.time.dt;
  if (c.thermal && c.thermal->no_flow.enabled) r.no_flow_temperature = c.thermal->no_flow.temperature;
  return r;
}

RunInfo run_info(const nlohmann::json& j) {
  RunInfo r;
  if (j.contains("name") && j["name"].is_string()) r.name = j["name"].get<std::string>();
  std::string model = "newtonian";
  if (j.contains("fluid") && j["fluid"].is_object() && j["fluid"].contains("model") &&
      j["fluid"]["model"].is_string())
    model = j["fluid"]["model"].get<std::string>();
  r.label = r.name + " (" + model + ")";
  r.length = number_at(j, {"domain", "length"}, 1);
  r.height = number_at(j, {"domain", "height"}, 1);
  r.filling = j.contains("filling") && j["filling"].is_object();
  if (r.filling) {
    r.inlet_velocity = number_at(j, {"filling", "inlet_velocity"}, 1);
    r.buffer_length = number_at(j, {"filling", "buffer_length"}, 1);
  }
  if (j.contains("particles") && j["particles"].is_object()) {
    const auto& p = j["particles"];
    r.particle_radius = number_at(p, {"radius"}, 0.025);
    if (p.contains("injection") && p["injection"].is_object())
      r.injection_interval = number_at(p, {"injection", "interval"}, 1);
    if (p.contains("lubrication") && p["lubrication"].is_object() && p["lubrication"].contains("enabled") &&
        p["lubrication"]["enabled"].is_boolean() && p["lubrication"]["enabled"].get<bool>())
      r.contact_fraction = number_at(p, {"lubrication", "cutoff"}, 0.5);
  }
  r.dt = number_at(j, {"time", "dt"}, 0);
  if (j.contains("thermal") && j["thermal"].is_object() && j["thermal"].contains("no_flow") &&
      j["thermal"]["no_flow"].is_object())
    r.no_flow_temperature = number_at(j["thermal"], {"no_flow", "temperature"}, 0.3);
  return r;
}

namespace {

/// A CSV file as a header → column index map and rows of numbers, with the line of each row.
struct Table {
  std::string path;
  std::map<std::string, int> column;
  std::vector<std::vector<double>> rows;
  std::vector<int> line;  ///< of each row, 1-based (the header is line 1)
  int torn_line = 0;      ///< a last line cut short (dropped), 0 if none
  std::string torn_what;
  int col(const std::string& name) const {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error("'" + path + "' has no column '" + name + "'");
    return it->second;
  }
  bool has(const std::string& name) const { return column.count(name) > 0; }
  /// Keeps the rows whose value in column c is below t_end.
  void keep_before(int c, double t_end) {
    std::size_t k = 0;
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (rows[r][c] < t_end) {
        if (k != r) rows[k] = std::move(rows[r]), line[k] = line[r];
        ++k;
      }
    rows.resize(k), line.resize(k);
  }
};

/// The table of a file that does not exist: no columns, no rows.
Table absent_table(const std::string& path) {
  Table t;
  t.path = path;
  return t;
}

/// Why a line is not a row of n numbers ("" if it is one); the numbers go to row.
std::string parse_row(const std::string& text, std::size_t n, std::vector<double>& row) {
  row.clear();
  const char* p = text.c_str();
  while (true) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || (*end != ',' && *end != '\0' && *end != '\r'))
      return fmt::format("field {} is not a number", row.size() + 1);
    row.push_back(v);
    if (*end != ',') break;
    p = end + 1;
  }
  if (row.size() != n) return fmt::format("{} fields, the header has {}", row.size(), n);
  return "";
}

/// The whole of a gzip file, decompressed (zlib's gzread; a committed run keeps particles.csv as
/// particles.csv.gz, docs/runs/ensembles/README.md).
std::string gunzip_file(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  std::string text;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  int err = Z_OK;
  const std::string why = n < 0 ? gzerror(f, &err) : "";
  // a stream cut short reads as its beginning: only gzclose tells (Z_BUF_ERROR)
  const int closed = gzclose(f);
  if (n < 0) throw std::invalid_argument("'" + path + "' is not a readable gzip file (" + why + ")");
  if (closed != Z_OK)
    throw std::invalid_argument("'" + path + "' is cut short or damaged (gzip stream incomplete, zlib code " +
                                std::to_string(closed) + "): use the run's own files");
  return text;
}

/// Reads a table (a gzip copy when path ends in .gz); its last line when cut short (no line end,
/// or not a row of numbers: what a run killed while writing it, or a cut copy, leaves) is dropped
/// and noted. A line before the last that is not a row is an error naming it.
Table read_table(const std::string& path) {
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  std::ifstream file;
  std::istringstream text;
  if (gz) {
    text.str(gunzip_file(path));
  } else {
    file.open(path, std::ios::binary);
    if (!file) throw std::runtime_error("cannot open '" + path + "'");
  }
  std::istream& in = gz ? static_cast<std::istream&>(text) : file;
  Table t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) return t;
  {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    int k = 0;
    std::string name;
    std::stringstream ss(line);
    while (std::getline(ss, name, ',')) t.column[name] = k++;
  }
  const std::size_t n = t.column.size();
  std::vector<double> row;
  for (int number = 2; std::getline(in, line); ++number) {
    const bool no_line_end = in.eof();  // getline stopped at the end of the file, not at a '\n'
    const bool last = no_line_end || in.peek() == std::char_traits<char>::eof();
    std::string why = parse_row(line, n, row);
    if (why.empty() && no_line_end) why = "no line end";  // cut inside its last number, maybe
    if (why.empty()) {
      t.rows.push_back(row);
      t.line.push_back(number);
      continue;
    }
    if (!last)
      throw std::invalid_argument(
          fmt::format("'{}' line {}: not a row of the table ({}); the file is damaged before its end (a "
                      "cut or edited copy?): use the run's own files",
                      path, number, why));
    t.torn_line = number;
    t.torn_what = why;
  }
  return t;
}

/// wall_contacts.csv (columns by name; wall and level are words); a last line cut short is dropped.
std::vector<WallContactRow> read_wall_contacts(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  std::string line;
  std::vector<WallContactRow> out;
  if (!std::getline(in, line)) return out;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::map<std::string, std::size_t> col;
  {
    std::stringstream ss(line);
    std::string name;
    for (std::size_t k = 0; std::getline(ss, name, ','); ++k) col[name] = k;
  }
  for (const char* c : {"t", "step", "id", "set", "wall", "level", "threshold", "x", "y", "gap"})
    if (!col.count(c)) throw std::invalid_argument("'" + path + "' has no column '" + c + "'");
  for (int number = 2; std::getline(in, line); ++number) {
    if (in.eof()) break;  // no line end: cut short
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) f.push_back(v);
    const bool last = in.peek() == std::char_traits<char>::eof();
    try {
      if (f.size() != col.size()) throw std::invalid_argument("field count");
      auto num = [&](const char* c) { return std::stod(f.at(col.at(c))); };
      WallContactRow r;
      r.t = num("t"), r.step = static_cast<int>(num("step")), r.id = static_cast<int>(num("id"));
      r.set = static_cast<int>(num("set"));
      r.wall = f[col.at("wall")], r.level = f[col.at("level")];
      r.threshold = num("threshold"), r.x = num("x"), r.y = num("y"), r.gap = num("gap");
      out.push_back(r);
    } catch (const std::exception&) {
      if (last) break;
      throw std::invalid_argument(
          fmt::format("'{}' line {}: not a row of the table; the file is damaged "
                      "before its end (a cut or edited copy?): use the run's own files",
                      path, number));
    }
  }
  return out;
}

/// The rows of column c (a time) in blocks of one value each: (value, first row, row count).
struct TimeBlock {
  double t;
  std::size_t first, count;
};
std::vector<TimeBlock> time_blocks(const Table& t, int c) {
  std::vector<TimeBlock> b;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (b.empty() || !same_time(b.back().t, t.rows[r][c])) b.push_back({t.rows[r][c], r, 0});
    ++b.back().count;
  }
  return b;
}

std::string quoted(const std::string& path) { return "'" + path + "'"; }

/// What is wrong with the output at time t (empty: it is complete).
struct Gap {
  double t;
  std::string what;
};

/// The completeness rules of load_run on the tables read (any may be empty: the file is absent).
/// Returns the bound below which rows are kept (+inf: all), adding the warnings.
double complete_until(const fs::path& dir, const Table& particles, const Table& front, const Table& log,
                      const std::optional<nlohmann::json>& summary, std::vector<std::string>& warnings) {
  constexpr double none = std::numeric_limits<double>::infinity();
  // the output times: front.csv has a row at every one, particles.csv at those with particles
  const auto pb =
      particles.column.empty() ? std::vector<TimeBlock>{} : time_blocks(particles, particles.col("t"));
  const auto fb = front.column.empty() ? std::vector<TimeBlock>{} : time_blocks(front, front.col("t"));
  std::vector<double> times;
  for (const auto* blocks : {&pb, &fb})
    for (const auto& b : *blocks) times.push_back(b.t);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), same_time), times.end());
  // a log without rows (written by something other than a run's steps) cannot say what is complete
  const bool with_log = !log.rows.empty() && log.has("t") && log.has("n_particles");
  auto find = [](const std::vector<TimeBlock>& blocks, double t) -> const TimeBlock* {
    const auto it = std::lower_bound(blocks.begin(), blocks.end(), t - 1e-9 * std::max(1.0, std::abs(t)),
                                     [](const TimeBlock& b, double v) { return b.t < v; });
    return it != blocks.end() && same_time(it->t, t) ? &*it : nullptr;
  };
  const auto lb = with_log ? time_blocks(log, log.col("t")) : std::vector<TimeBlock>{};
  const std::string pname = quoted(particles.path), fname = quoted(front.path), lname = quoted(log.path);
  auto gap_at = [&](double t) -> std::string {
    const TimeBlock* p = find(pb, t);
    const std::size_t n_rows = p ? p->count : 0;
    const std::string rows =
        p ? fmt::format("{} has {} rows at t = {:g} (lines {}–{})", pname, n_rows, t,
                        particles.line[p->first], particles.line[p->first + p->count - 1])
          : fmt::format("{} has no rows at t = {:g}", pname, t);
    if (!fb.empty() && !find(fb, t)) return fmt::format("{} has no row at t = {:g}", fname, t);
    if (with_log) {
      const TimeBlock* l = find(lb, t);
      if (!l)
        return fmt::format("{} has no row at t = {:g} (the run stopped while writing that output)", lname, t);
      const int n = static_cast<int>(log.rows[l->first][log.col("n_particles")]);
      if (!particles.column.empty() && static_cast<int>(n_rows) != n)
        return fmt::format("{}, {} says {} particles then (line {})", rows, lname, n, log.line[l->first]);
    }
    return "";
  };
  double cut = none;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string what = gap_at(times[k]);
    if (what.empty()) {
      if (cut != none)  // complete outputs after an incomplete one: rows are missing inside the file
        throw std::invalid_argument(fmt::format(
            "'{}': the output at t = {:g} is incomplete ({}) but later ones are not: the files are damaged "
            "before their end (a cut or edited copy?): use the run's own files",
            dir.string(), cut, warnings.back()));
      continue;
    }
    if (cut == none) {
      cut = times[k];
      warnings.push_back(what);
    }
  }
  double keep_below = cut == none ? none : cut - 1e-9 * std::max(1.0, std::abs(cut));
  for (const Table* t : {&particles, &front, &log})
    if (t->torn_line)
      warnings.push_back(
          fmt::format("{} line {} is cut short ({}): left out", quoted(t->path), t->torn_line, t->torn_what));
  // a continuation (--restart to a later end) killed after the earlier run's summary.json
  if (summary && summary->contains("simulated_time") && (*summary)["simulated_time"].is_number()) {
    const double end = (*summary)["simulated_time"].get<double>();
    const bool past = with_log ? !lb.empty() && lb.back().t > end && !same_time(lb.back().t, end)
                               : !times.empty() && times.back() > end && !same_time(times.back(), end);
    if (past) {
      const double after = end + 1e-9 * std::max(1.0, std::abs(end));
      warnings.push_back(
          with_log ? fmt::format("{} runs to t = {:g} (line {}), past summary.json's end t = {:g}: a "
                                 "continuation (--restart to a later end) that did not finish; its data "
                                 "after t = {:g} are left out",
                                 lname, lb.back().t, log.line.back(), end, end)
                   : fmt::format("the tables run past summary.json's end t = {:g}: a continuation that did "
                                 "not finish; its data after t = {:g} are left out",
                                 end, end));
      keep_below = std::min(keep_below, after);
    }
  }
  return keep_below;
}

}  // namespace

bool same_time(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

RunData load_run(const std::string& outdir, std::optional<RunInfo> info) {
  const fs::path dir(outdir);
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (ec) throw std::invalid_argument("cannot read '" + outdir + "': " + ec.message());
  if (!exists) throw std::invalid_argument("'" + outdir + "' does not exist");
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument("'" + outdir + "' is not a directory");
  const bool has_summary = fs::exists(dir / "summary.json");
  if (!has_summary && !fs::exists(dir / "front.csv") && !fs::exists(dir / "particles.csv") &&
      !fs::exists(dir / "particles.csv.gz"))
    throw std::invalid_argument("'" + outdir +
                                "' holds no run (no summary.json, front.csv or particles.csv); give the "
                                "output directory of `moldfill run`");
  RunData d;
  nlohmann::json summary_json;
  if (info) {
    d.info = *info;
  } else {
    if (!has_summary)
      throw std::invalid_argument("'" + outdir +
                                  "' has no summary.json (the run did not finish); rerun it or wait");
    nlohmann::json& j = summary_json;
    try {
      j = nlohmann::json::parse(io::read_file((dir / "summary.json").string()));
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument("'" + (dir / "summary.json").string() + "' is not valid JSON: " + e.what());
    }
    d.info = run_info(j.contains("resolved_case") ? j["resolved_case"] : nlohmann::json::object());
    if (d.info.name == "run" && j.contains("case_name") && j["case_name"].is_string()) {
      d.info.name = j["case_name"].get<std::string>();
      d.info.label = d.info.name;
    }
  }
  // a table's file: TABLE.csv, or its packed copy TABLE.csv.gz where only that exists
  auto table = [&](const fs::path& p) {
    const std::string plain = p.string(), packed = plain + ".gz";
    const bool has_plain = fs::exists(plain), has_packed = fs::exists(packed);
    if (has_plain && has_packed)
      d.warnings.push_back(fmt::format("'{}' and '{}' both exist: '{}' is read", plain, packed, plain));
    return has_plain ? read_table(plain) : has_packed ? read_table(packed) : absent_table(plain);
  };
  Table particles = table(dir / "particles.csv"), front = table(dir / "front.csv"),
        contours = table(dir / "figures" / "front_contours.csv"), log = table(dir / "log.csv"),
        frozen = table(dir / "frozen.csv");
  // a summary of the run that wrote these tables (not checked at the end of a run: info given)
  std::optional<nlohmann::json> summary;
  if (!info && has_summary) summary = summary_json;
  const double keep_below = complete_until(dir, particles, front, log, summary, d.warnings);
  if (contours.torn_line)
    d.warnings.push_back(fmt::format("'{}' line {} is cut short ({}): left out", contours.path,
                                     contours.torn_line, contours.torn_what));
  if (keep_below < std::numeric_limits<double>::infinity()) {
    for (Table* t : {&particles, &front, &contours, &frozen})
      if (!t->column.empty()) t->keep_before(t->col("t"), keep_below);
  }
  if (!particles.column.empty()) {
    const int ct = particles.col("t"), ci = particles.col("id"), cs = particles.col("set"),
              cx = particles.col("x"), cy = particles.col("y");
    d.particles.reserve(particles.rows.size());
    for (const auto& r : particles.rows)
      d.particles.push_back({r[ct], static_cast<int>(r[ci]), static_cast<int>(r[cs]), r[cx], r[cy]});
  }
  if (!front.column.empty()) {
    const int ct = front.col("t"), cv = front.col("fluid_volume"), cc = front.col("front_x_center"),
              cw = front.col("front_x_wall");
    for (const auto& r : front.rows) d.front.push_back({r[ct], r[cv], r[cc], r[cw]});
  }
  if (!frozen.column.empty()) {
    const int ct = frozen.col("t"), cx = frozen.col("x"), cb = frozen.col("frozen_bottom"),
              ctop = frozen.col("frozen_top"), cbulk = frozen.col("bulk_temperature"),
              cqb = frozen.col("wall_heat_flux_bottom"), cqt = frozen.col("wall_heat_flux_top");
    for (const auto& r : frozen.rows)
      d.frozen.push_back({r[ct], r[cx], r[cb], r[ctop], r[cbulk], r[cqb], r[cqt]});
  }
  if (!contours.column.empty()) {
    const int ct = contours.col("t"), a = contours.col("x0"), b = contours.col("y0"), c = contours.col("x1"),
              e = contours.col("y1");
    for (const auto& r : contours.rows) {
      if (d.contours.empty() || !same_time(d.contours.back().t, r[ct])) d.contours.push_back({r[ct], {}});
      d.contours.back().segments.push_back({r[a], r[b], r[c], r[e]});
    }
  }
  if (const auto p = dir / "figures" / "last_state.bin"; fs::exists(p))
    d.last = io::read_field_snapshot(p.string());
  if (const auto p = dir / "wall_contacts.csv"; fs::exists(p)) {
    d.wall_contacts = read_wall_contacts(p.string());
    auto& w = *d.wall_contacts;
    w.erase(std::remove_if(w.begin(), w.end(), [&](const WallContactRow& r) { return !(r.t < keep_below); }),
            w.end());
  }
  if (keep_below < std::numeric_limits<double>::infinity()) {
    double kept = -std::numeric_limits<double>::infinity();
    for (const auto& f : d.front) kept = std::max(kept, f.t);
    for (const auto& r : d.particles) kept = std::max(kept, r.t);
    if (d.last && !(d.last->t <= kept || same_time(d.last->t, kept))) {
      d.warnings.push_back(fmt::format(
          "'{}' is of t = {:g}, after the data kept: left out (no shear-rate findings or shear_rate.png)",
          (dir / "figures" / "last_state.bin").string(), d.last->t));
      d.last.reset();
    }
    if (kept > -std::numeric_limits<double>::infinity())
      d.warnings.push_back(
          fmt::format("'{}': the data are used up to t = {:g}, the last complete output time", outdir, kept));
  }
  return d;
}

void print_warnings(const RunData& d) {
  for (const auto& w : d.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

}  // namespace moldfill::rundata
