#include "rundata/RunData.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
  }
  return r;
}

namespace {

/// A CSV file as a header → column index map and rows of numbers.
struct Table {
  std::map<std::string, int> column;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name, const std::string& path) const {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error("'" + path + "' has no column '" + name + "'");
    return it->second;
  }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  Table t;
  std::string line;
  if (!std::getline(in, line)) return t;
  {
    int k = 0;
    std::string name;
    std::stringstream ss(line);
    while (std::getline(ss, name, ',')) t.column[name] = k++;
  }
  const std::size_t n = t.column.size();
  while (std::getline(in, line)) {
    std::vector<double> row;
    row.reserve(n);
    const char* p = line.c_str();
    while (*p) {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      p = end;
      if (*p == ',')
        ++p;
      else
        break;
    }
    if (row.size() == n) t.rows.push_back(std::move(row));  // a torn last line is skipped
  }
  return t;
}

}  // namespace

bool same_time(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

RunData load_run(const std::string& outdir, std::optional<RunInfo> info) {
  const fs::path dir(outdir);
  if (!fs::is_directory(dir)) throw std::invalid_argument("'" + outdir + "' is not a directory");
  const bool has_summary = fs::exists(dir / "summary.json");
  if (!has_summary && !fs::exists(dir / "front.csv") && !fs::exists(dir / "particles.csv"))
    throw std::invalid_argument("'" + outdir +
                                "' holds no run (no summary.json, front.csv or particles.csv); give the "
                                "output directory of `moldfill run`");
  RunData d;
  if (info) {
    d.info = *info;
  } else {
    if (!has_summary)
      throw std::invalid_argument("'" + outdir +
                                  "' has no summary.json (the run did not finish); rerun it or wait");
    nlohmann::json j;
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
  if (const auto p = dir / "particles.csv"; fs::exists(p)) {
    const Table t = read_table(p.string());
    if (!t.column.empty()) {
      const int ct = t.col("t", p), ci = t.col("id", p), cs = t.col("set", p), cx = t.col("x", p),
                cy = t.col("y", p);
      d.particles.reserve(t.rows.size());
      for (const auto& r : t.rows)
        d.particles.push_back({r[ct], static_cast<int>(r[ci]), static_cast<int>(r[cs]), r[cx], r[cy]});
    }
  }
  if (const auto p = dir / "front.csv"; fs::exists(p)) {
    const Table t = read_table(p.string());
    if (!t.column.empty()) {
      const int ct = t.col("t", p), cv = t.col("fluid_volume", p), cc = t.col("front_x_center", p),
                cw = t.col("front_x_wall", p);
      for (const auto& r : t.rows) d.front.push_back({r[ct], r[cv], r[cc], r[cw]});
    }
  }
  if (const auto p = dir / "figures" / "front_contours.csv"; fs::exists(p)) {
    const Table t = read_table(p.string());
    if (!t.column.empty()) {
      const int ct = t.col("t", p), a = t.col("x0", p), b = t.col("y0", p), c = t.col("x1", p),
                e = t.col("y1", p);
      for (const auto& r : t.rows) {
        if (d.contours.empty() || !same_time(d.contours.back().t, r[ct])) d.contours.push_back({r[ct], {}});
        d.contours.back().segments.push_back({r[a], r[b], r[c], r[e]});
      }
    }
  }
  if (const auto p = dir / "figures" / "last_state.bin"; fs::exists(p))
    d.last = io::read_field_snapshot(p.string());
  return d;
}

}  // namespace moldfill::rundata
