// io/: the .vtu/.pvd writer (parsed back), the CSV tables, summary.json, the output directory.
#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>

#include "../common/sim_util.h"
#include "../common/test_util.h"
#include "io/csv.h"
#include "io/output_writer.h"
#include "io/summary.h"
#include "io/vtk.h"

namespace fs = std::filesystem;
using namespace moldfill;
using namespace moldfill::test;

namespace {

std::vector<std::string> split(const std::string& s, char sep = ',') {
  std::vector<std::string> r(1);
  for (const char ch : s) {
    if (ch == sep)
      r.emplace_back();
    else
      r.back() += ch;
  }
  return r;
}

/// A minimal reader of the .vtu layout we write (appended raw, UInt64 headers).
struct Vtu {
  std::string xml;   // everything before the appended block
  std::string blob;  // the bytes after '_'
  explicit Vtu(const std::string& text) {
    const std::string tag = "<AppendedData encoding=\"raw\">";
    const auto at = text.find(tag);
    if (at == std::string::npos) throw std::runtime_error("no raw AppendedData");
    const auto underscore = text.find('_', at + tag.size());
    xml = text.substr(0, at);
    blob = text.substr(underscore + 1);
  }
  int attribute(const std::string& name) const {
    std::smatch m;
    if (!std::regex_search(xml, m, std::regex(name + "=\"([0-9]+)\""))) throw std::runtime_error(name);
    return std::stoi(m[1].str());
  }
  /// The DataArray element whose opening tag matches pattern.
  std::string element(const std::string& pattern) const {
    std::smatch m;
    if (!std::regex_search(xml, m, std::regex("<DataArray[^>]*" + pattern + "[^>]*>")))
      throw std::runtime_error("no DataArray " + pattern);
    return m[0].str();
  }
  template <class T>
  std::vector<T> array_at(const std::string& tag, const char* type) const {
    EXPECT_NE(tag.find(std::string("type=\"") + type + "\""), std::string::npos) << tag;
    std::smatch m;
    std::regex_search(tag, m, std::regex("offset=\"([0-9]+)\""));
    const std::size_t offset = std::stoull(m[1].str());
    std::uint64_t n_bytes = 0;
    std::memcpy(&n_bytes, blob.data() + offset, sizeof n_bytes);
    std::vector<T> r(n_bytes / sizeof(T));
    std::memcpy(r.data(), blob.data() + offset + sizeof n_bytes, n_bytes);
    return r;
  }
  template <class T>
  std::vector<T> named(const std::string& name, const char* type) const {
    return array_at<T>(element("Name=\"" + name + "\""), type);
  }
  std::vector<double> points() const {
    const auto at = xml.find("<Points>");
    const Vtu sub = *this;
    std::smatch m;
    const std::string rest = xml.substr(at);
    std::regex_search(rest, m, std::regex("<DataArray[^>]*>"));
    return array_at<double>(m[0].str(), "Float64");
  }
};

sim::Case io_case(int nx, int ny, double L, double H) {
  sim::Case c;
  c.name = "io-test";
  c.nx = nx;
  c.ny = ny;
  c.length = L;
  c.height = H;
  c.fluid = rheology::Newtonian{2.0};
  return c;
}

}  // namespace

TEST(IoVtk, BiquadraticQuadRoundTrip) {
  TempDir tmp;
  const mesh::Grid g(3, 2, 3.0, 1.0);
  sim::Case c = io_case(3, 2, 3.0, 1.0);
  c.filling = sim::Filling{};
  c.filling->inlet_velocity = 1.5;
  sim::State s;
  s.t = 0.25;
  s.step = 7;
  // u = x² + y, v = x y: Q2 interpolates it exactly, so nodal γ̇ is the exact one.
  s.flow = q2_interpolate(g, [](double x, double y) { return std::array<double, 2>{x * x + y, x * y}; });
  for (int e = 0; e < g.n_elements(); ++e) {  // p = 1 + x + 2y, continuous
    const auto xc = g.element_center(e);
    s.flow.pressure[3 * e] = 1 + xc[0] + 2 * xc[1];
    s.flow.pressure[3 * e + 1] = 1;
    s.flow.pressure[3 * e + 2] = 2;
  }
  const fs::path file = tmp.path() / "f.vtu";
  io::write_fields_vtu(file.string(), c, g, s);
  const Vtu vtu(read_text(file));

  const int n_points = 7 * 5, n_cells = 6;
  EXPECT_EQ(vtu.attribute("NumberOfPoints"), n_points);
  EXPECT_EQ(vtu.attribute("NumberOfCells"), n_cells);
  EXPECT_NE(vtu.xml.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(vtu.element("Name=\"TimeValue\"").find("Float64"), std::string::npos);
  EXPECT_NE(vtu.xml.find("format=\"ascii\">0.25</DataArray>"), std::string::npos);
  EXPECT_NE(vtu.xml.find("Name=\"CYCLE\" NumberOfTuples=\"1\" format=\"ascii\">7</DataArray>"),
            std::string::npos);
  // "io-test" as VTK ASCII string codes, 0-terminated
  EXPECT_NE(vtu.xml.find(">105 111 45 116 101 115 116 0</DataArray>"), std::string::npos);
  EXPECT_EQ(vtu.xml.find("Name=\"phi\""), std::string::npos);  // no φ in the state

  const auto types = vtu.named<std::uint8_t>("types", "UInt8");
  ASSERT_EQ(types.size(), static_cast<std::size_t>(n_cells));
  for (const auto t : types) EXPECT_EQ(t, 28);
  const auto offsets = vtu.named<std::int64_t>("offsets", "Int64");
  ASSERT_EQ(offsets.size(), static_cast<std::size_t>(n_cells));
  EXPECT_EQ(offsets.front(), 9);
  EXPECT_EQ(offsets.back(), 9 * n_cells);
  const auto conn = vtu.named<std::int64_t>("connectivity", "Int64");
  ASSERT_EQ(conn.size(), static_cast<std::size_t>(9 * n_cells));
  const auto pts = vtu.points();
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(3 * n_points));

  // Cell (1, 1) is [1, 2] × [0.5, 1]: VTK type-28 order is corners CCW, mid-edges bottom,
  // right, top, left, centre.
  const int e = g.element(1, 1);
  const double expect[9][2] = {{1, 0.5},  {2, 0.5}, {2, 1},    {1, 1},     {1.5, 0.5},
                               {2, 0.75}, {1.5, 1}, {1, 0.75}, {1.5, 0.75}};
  for (int k = 0; k < 9; ++k) {
    const auto p = conn[9 * e + k];
    EXPECT_DOUBLE_EQ(pts[3 * p], expect[k][0]) << "node " << k;
    EXPECT_DOUBLE_EQ(pts[3 * p + 1], expect[k][1]) << "node " << k;
    EXPECT_EQ(pts[3 * p + 2], 0.0);
  }

  const auto vel = vtu.named<double>("velocity", "Float64");
  const auto pert = vtu.named<double>("perturbed_velocity", "Float64");
  const auto pres = vtu.named<double>("pressure", "Float64");
  const auto gam = vtu.named<double>("shear_rate", "Float64");
  const auto visc = vtu.named<double>("viscosity", "Float64");
  const auto pmean = vtu.named<double>("pressure_mean", "Float64");
  ASSERT_EQ(vel.size(), static_cast<std::size_t>(3 * n_points));
  ASSERT_EQ(pres.size(), static_cast<std::size_t>(n_points));
  ASSERT_EQ(pmean.size(), static_cast<std::size_t>(n_cells));
  for (int p = 0; p < n_points; ++p) {
    const double x = pts[3 * p], y = pts[3 * p + 1];
    EXPECT_EQ(vel[3 * p], x * x + y);  // written without loss
    EXPECT_EQ(vel[3 * p + 1], x * y);
    EXPECT_EQ(vel[3 * p + 2], 0.0);
    EXPECT_DOUBLE_EQ(pert[3 * p], x * x + y - 1.5);
    EXPECT_EQ(pert[3 * p + 1], x * y);
    EXPECT_NEAR(pres[p], 1 + x + 2 * y, 1e-13);
    // ux = 2x, uy = 1, vx = y, vy = x
    EXPECT_NEAR(gam[p], std::sqrt(8 * x * x + 2 * x * x + (1 + y) * (1 + y)), 1e-12);
    EXPECT_DOUBLE_EQ(visc[p], 2.0);  // φ = 1 without φ: pure fluid
  }
  for (int k = 0; k < n_cells; ++k) EXPECT_EQ(pmean[k], s.flow.pressure[3 * k]);
}

// Graded rows (mesh.wall_cell): the points sit at the rows' true y, so ParaView shows the true
// geometry, and the nodal values are those of the field there.
TEST(IoVtk, GradedRowsAreWrittenAtTheirTrueHeights) {
  TempDir tmp;
  const mesh::Grid g(3, 6, 3.0, 1.0, false, 0.05);
  ASSERT_TRUE(g.graded());
  sim::Case c = io_case(3, 6, 3.0, 1.0);
  c.wall_cell = 0.05;
  sim::State s;
  s.flow = q2_interpolate(g, [](double x, double y) { return std::array<double, 2>{x * x + y * y, x * y}; });
  const fs::path file = tmp.path() / "g.vtu";
  io::write_fields_vtu(file.string(), c, g, s);
  const Vtu vtu(read_text(file));
  const int n_cols = 7, n_rows = 13;
  ASSERT_EQ(vtu.attribute("NumberOfPoints"), n_cols * n_rows);
  const auto pts = vtu.points();
  const auto vel = vtu.named<double>("velocity", "Float64");
  const auto gam = vtu.named<double>("shear_rate", "Float64");
  EXPECT_EQ(pts[3 * (n_cols * 1) + 1], 0.025);  // the middle of the 0.05 wall row
  EXPECT_EQ(pts[3 * (n_cols * 2) + 1], 0.05);
  for (int J = 0; J < n_rows; ++J)
    for (int I = 0; I < n_cols; ++I) {
      const int p = I + n_cols * J;
      EXPECT_EQ(pts[3 * p], 0.5 * I);
      EXPECT_EQ(pts[3 * p + 1], g.q2_row_y(J)) << "row " << J;
      const double x = pts[3 * p], y = pts[3 * p + 1];
      EXPECT_NEAR(vel[3 * p], x * x + y * y, 1e-13);
      // ux = 2x, uy = 2y, vx = y, vy = x
      EXPECT_NEAR(gam[p], std::sqrt(8 * x * x + 2 * x * x + 9 * y * y), 1e-12);
    }
  // the cells: corner 2 of cell (0, 0) is lattice point (2, 2) (VTK type-28 order)
  const auto conn = vtu.named<std::int64_t>("connectivity", "Int64");
  EXPECT_EQ(conn[2], 2 + n_cols * 2);
  EXPECT_EQ(io::nodal_fields(c, g, s).ys, std::vector<double>(g.q2_row_ys().begin(), g.q2_row_ys().end()));
}

TEST(IoVtk, WriteErrorNamesTheFileAndTheCause) {
  // the temporary file of the write is /dev/full: every write fails with ENOSPC
  TempDir tmp;
  const mesh::Grid g(3, 2, 3.0, 1.0);
  const sim::Case c = io_case(3, 2, 3.0, 1.0);
  sim::State s;
  s.flow = q2_interpolate(g, [](double x, double y) { return std::array<double, 2>{x, y}; });
  const fs::path file = tmp.path() / "fields_000007.vtu";
  fs::create_symlink("/dev/full", tmp.path() / "fields_000007.vtu.tmp");
  try {
    io::write_fields_vtu(file.string(), c, g, s);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(std::strerror(ENOSPC)), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(file));
}

TEST(IoVtk, DiscontinuousFieldsAreAveragedAtSharedNodes) {
  const mesh::Grid g(2, 1, 2.0, 1.0);
  sim::Case c = io_case(2, 1, 2.0, 1.0);
  c.fluid = rheology::Newtonian{1.0};
  c.air_viscosity = 0.0;
  sim::State s;
  s.flow = q2_interpolate(g, [](double, double) { return std::array<double, 2>{0, 0}; });
  s.flow.pressure = {3, 0, 0, 5, 0, 0};
  s.phi = {1, 1, 1, 1, 0, 0, 0, 0};
  const auto f = io::nodal_fields(c, g, s);
  ASSERT_EQ(f.n_cols, 5);
  ASSERT_EQ(f.phi.size(), 15u);
  const int mid = 2 + 5 * 1;  // node (2, 1) on the shared edge
  EXPECT_DOUBLE_EQ(f.phi[mid], 0.5);
  EXPECT_DOUBLE_EQ(f.pressure[mid], 4.0);
  EXPECT_DOUBLE_EQ(f.viscosity[mid], 0.5);  // mean of η* = 1 (fluid) and 0 (air)
  EXPECT_DOUBLE_EQ(f.phi[1 + 5], 1.0);
  EXPECT_DOUBLE_EQ(f.pressure[3 + 5], 5.0);
}

TEST(IoVtk, PeriodicSeamColumnIsDuplicated) {
  const mesh::Grid g(2, 1, 2.0, 1.0, true);
  sim::Case c = io_case(2, 1, 2.0, 1.0);
  c.periodic_x = true;
  sim::State s;
  s.flow = q2_interpolate(g, [](double x, double y) { return std::array<double, 2>{std::cos(x) + y, y}; });
  s.flow.pressure = {1, 0, 0, 3, 0, 0};
  const auto f = io::nodal_fields(c, g, s);
  ASSERT_EQ(f.n_points(), 15);
  for (int J = 0; J < 3; ++J) {
    EXPECT_EQ(f.u[4 + 5 * J], f.u[5 * J]);
    EXPECT_EQ(f.v[4 + 5 * J], f.v[5 * J]);
    EXPECT_DOUBLE_EQ(f.pressure[5 * J], 2.0);  // seam shared by elements 1 and 0
    EXPECT_DOUBLE_EQ(f.pressure[4 + 5 * J], 2.0);
  }
  TempDir tmp;
  io::write_fields_vtu((tmp.path() / "p.vtu").string(), c, g, s);
  const Vtu vtu(read_text(tmp.path() / "p.vtu"));
  EXPECT_EQ(vtu.attribute("NumberOfPoints"), 15);
  const auto pts = vtu.points();
  EXPECT_DOUBLE_EQ(pts[3 * 4], 2.0);  // column 2nx sits at x = L, not wrapped
}

TEST(IoVtk, PvdListsEntriesAndIsRewritten) {
  TempDir tmp;
  const auto path = (tmp.path() / "fields.pvd").string();
  {
    io::PvdCollection pvd(path);
    pvd.add(0.0, "fields/fields_000000.vtu");
    pvd.add(0.5, "fields/fields_000200.vtu");
  }
  auto text = read_text(path);
  EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("timestep=\"0.5\" group=\"\" part=\"0\" file=\"fields/fields_000200.vtu\""),
            std::string::npos);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  // A restart from t = 0.25 reads the series back and replaces what comes after.
  io::PvdCollection again(path, true);
  ASSERT_EQ(again.entries().size(), 2u);
  again.add(0.25, "fields/fields_000100.vtu");
  ASSERT_EQ(again.entries().size(), 2u);
  text = read_text(path);
  EXPECT_EQ(text.find("fields_000200"), std::string::npos);
  EXPECT_NE(text.find("fields_000100"), std::string::npos);
}

TEST(IoCsv, HeaderOnceRowsWholeAndCellCountChecked) {
  TempDir tmp;
  const auto path = (tmp.path() / "a.csv").string();
  {
    io::CsvWriter w(path, {"a", "b", "c"});
    w.row({1, 0.1, "x"});
    EXPECT_THROW(w.row({1, 2}), std::logic_error);
    w.flush();
    EXPECT_EQ(read_lines(path), (std::vector<std::string>{"a,b,c", "1,0.1,x"}));
  }
  {
    io::CsvWriter w(path, {"a", "b", "c"}, true);  // append: no second header
    w.row({2, 1.0 / 3.0, "y"});
  }
  EXPECT_EQ(read_lines(path), (std::vector<std::string>{"a,b,c", "1,0.1,x", "2,0.3333333333,y"}));
  io::drop_csv_rows_from(path, 1, 0.3);
  EXPECT_EQ(read_lines(path), (std::vector<std::string>{"a,b,c", "1,0.1,x"}));
}

TEST(IoProbes, HeaderAndValuesForALinearField) {
  TempDir tmp;
  sim::Case c = io_case(4, 2, 2.0, 1.0);
  c.output.fields = false;
  c.output.probes = {{0.3, 0.7}, {1.0, 0.5}};
  c.output.lines = {{{0.5, 0.0}, {0.5, 1.0}, 5}};
  const mesh::Grid g(c.nx, c.ny, c.length, c.height);
  sim::State s;
  s.t = 1.5;
  // u = 1 + 2x + 3y, v = 4 - x - 2y (divergence free): ux = 2, uy = 3, vx = -1, vy = -2
  auto uf = [](double x, double y) { return 1 + 2 * x + 3 * y; };
  auto vf = [](double x, double y) { return 4 - x - 2 * y; };
  s.flow = q2_interpolate(g, [&](double x, double y) { return std::array<double, 2>{uf(x, y), vf(x, y)}; });
  for (int e = 0; e < g.n_elements(); ++e) s.flow.pressure[3 * e] = 10 + e;  // piecewise constant
  const double gamma = std::sqrt(2 * 4.0 + 2 * 4.0 + 4.0);
  {
    io::OutputWriter out(c, g, tmp.path().string(), nlohmann::json::object());
    out.on_output(s);
  }
  const auto lines = read_lines(tmp.path() / "probes.csv");
  ASSERT_EQ(lines.size(), 1u + 2 + 5);
  EXPECT_EQ(lines[0], "t,probe,x,y,u,v,p,phi,shear_rate,viscosity");
  auto row = split(lines[1]);
  ASSERT_EQ(row.size(), 10u);
  EXPECT_EQ(row[0], "1.5");
  EXPECT_EQ(row[1], "p0");
  EXPECT_DOUBLE_EQ(std::stod(row[2]), 0.3);
  EXPECT_DOUBLE_EQ(std::stod(row[3]), 0.7);
  EXPECT_NEAR(std::stod(row[4]), uf(0.3, 0.7), 1e-9);
  EXPECT_NEAR(std::stod(row[5]), vf(0.3, 0.7), 1e-9);
  EXPECT_EQ(std::stod(row[6]), 10 + g.element(0, 1));
  EXPECT_EQ(std::stod(row[7]), 1.0);
  EXPECT_NEAR(std::stod(row[8]), gamma, 1e-9);
  EXPECT_EQ(std::stod(row[9]), 2.0);
  // p1 = (1, 0.5) is the corner of elements (1,0), (2,0), (1,1), (2,1): mean of their pressures
  row = split(lines[2]);
  EXPECT_EQ(row[1], "p1");
  EXPECT_DOUBLE_EQ(std::stod(row[6]), 10 + (1 + 2 + 5 + 6) / 4.0);
  // the line: l0:0 … l0:4, equally spaced, the last exactly at `to`
  for (int m = 0; m < 5; ++m) {
    row = split(lines[3 + m]);
    EXPECT_EQ(row[1], "l0:" + std::to_string(m));
    EXPECT_DOUBLE_EQ(std::stod(row[2]), 0.5);
    EXPECT_DOUBLE_EQ(std::stod(row[3]), 0.25 * m);
    EXPECT_NEAR(std::stod(row[4]), uf(0.5, 0.25 * m), 1e-9);
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "fields.pvd"));
}

TEST(IoOutputWriter, LogFieldsAndSummary) {
  TempDir tmp;
  sim::Case c = io_case(2, 2, 1.0, 1.0);
  c.name = "writer-test";
  const mesh::Grid g(c.nx, c.ny, c.length, c.height);
  sim::State s;
  s.flow = q2_interpolate(g, [](double, double y) { return std::array<double, 2>{y, 0}; });
  s.step = 3;
  s.t = 0.75;
  const nlohmann::json resolved = {{"name", "writer-test"}, {"mesh", {{"nx", 2}, {"ny", 2}}}};
  io::OutputWriter out(c, g, (tmp.path() / "run").string(), resolved);
  std::vector<sim::StepStats> steps(3);
  for (int k = 0; k < 3; ++k) {
    steps[k].step = k + 1;
    steps[k].t = 0.25 * (k + 1);
    steps[k].seconds = 0.1 * (k + 1);
    steps[k].picard_iterations = k + 2;
    steps[k].t_solve = 0.01 * (3 - k);
    steps[k].overlaps = 1;
    out.on_step(steps[k]);
  }
  out.on_output(s);
  out.summary().final_fluid_volume = 1.25;
  out.summary().factorizations = 4;
  out.on_finish(s, steps);

  const auto log = read_lines(tmp.path() / "run" / "log.csv");
  ASSERT_EQ(log.size(), 4u);
  EXPECT_EQ(log[0],
            "step,t,seconds,picard_iterations,n_particles,overlaps,wall_penetrations,points_outside,"
            "dropped_points,skipped_injections");
  EXPECT_EQ(log[2], "2,0.5,0.2,3,0,1,0,0,0,0");

  EXPECT_TRUE(fs::exists(tmp.path() / "run" / "fields" / "fields_000003.vtu"));
  EXPECT_NE(read_text(tmp.path() / "run" / "fields.pvd").find("file=\"fields/fields_000003.vtu\""),
            std::string::npos);

  const auto j = nlohmann::json::parse(read_text(tmp.path() / "run" / "summary.json"));
  for (const char* key : moldfill::test::summary_keys) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["case_name"], "writer-test");
  EXPECT_EQ(j["resolved_case"], resolved);
  EXPECT_EQ(j["steps"], 3);
  EXPECT_DOUBLE_EQ(j["simulated_time"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j["seconds_per_step"]["median"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["seconds_per_step"]["max"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["seconds_per_step"]["median_stages"]["solve"].get<double>(), 0.02);
  EXPECT_EQ(j["solver"]["picard_iterations_total"], 9);
  EXPECT_EQ(j["solver"]["picard_iterations_max"], 4);
  EXPECT_EQ(j["solver"]["factorizations"], 4);
  EXPECT_EQ(j["overlaps"], 3);
  EXPECT_DOUBLE_EQ(j["final_fluid_volume"].get<double>(), 1.25);
  EXPECT_TRUE(j["fluid_lost"].is_null());
  EXPECT_GE(j["wall_time"].get<double>(), 0.0);
  if (fs::exists("/proc/self/status")) {
    EXPECT_GT(j["peak_memory_bytes"].get<std::int64_t>(), 0);
  }
}

TEST(IoOutputDir, RefusesAPreviousRunWithoutOverwrite) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  io::prepare_output_dir(dir.string(), false);  // creates it
  ASSERT_TRUE(fs::is_directory(dir));
  io::prepare_output_dir(dir.string(), false);  // an empty directory is fine
  EXPECT_TRUE(fs::exists(dir / io::manifest_file_name));
  // files with outputs' names that moldfill did not write (not in the manifest) are refused
  std::ofstream(dir / "log.csv") << "step\n";
  for (const bool overwrite : {false, true}) {
    try {
      io::prepare_output_dir(dir.string(), overwrite);
      FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("log.csv', not written by moldfill"), std::string::npos)
          << e.what();
    }
  }
  // a run directory from before the manifest: its outputs are moldfill's
  fs::remove(dir / io::manifest_file_name);
  std::ofstream(dir / "notes.txt") << "mine\n";
  fs::create_directories(dir / "fields");
  std::ofstream(dir / "fields" / "fields_000000.vtu") << "x";
  std::ofstream(dir / "fields.pvd") << "x";
  fs::create_directories(dir / "checkpoints");
  try {
    io::prepare_output_dir(dir.string(), false);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir / "log.csv"));
  io::prepare_output_dir(dir.string(), true);
  EXPECT_FALSE(fs::exists(dir / "log.csv"));
  EXPECT_FALSE(fs::exists(dir / "fields"));
  EXPECT_FALSE(fs::exists(dir / "fields.pvd"));
  EXPECT_FALSE(fs::exists(dir / "checkpoints"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));  // not ours: kept
  std::ofstream(tmp.path() / "file") << "x";
  EXPECT_THROW(io::prepare_output_dir((tmp.path() / "file").string(), true), std::invalid_argument);
}

TEST(IoSummary, MedianOfOddAndEvenCounts) {
  EXPECT_EQ(io::median({}), 0.0);
  EXPECT_EQ(io::median({3, 1, 2}), 2.0);
  EXPECT_EQ(io::median({4, 1, 3, 2}), 2.5);
}
