// io/particles_output: particles.csv rows, particles/*.vtp polygons, and the OutputWriter's
// particle outputs (csv always, header only without particles; vtp + pvd with particles).
#include "io/particles_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "../common/test_util.h"
#include "concentration/concentration.h"
#include "io/csv.h"
#include "io/output_writer.h"

namespace fs = std::filesystem;
using namespace moldfill;
using namespace moldfill::test;

namespace {

std::vector<double> numbers(const std::string& line) {
  std::vector<double> r;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
  return r;
}

particles::ParticleSet three_particles() {
  particles::ParticleSet p;
  p.add(7, 1, 1.25, 0.5, 0.05, 16);
  p.add(8, 1, 2.5, 0.25, 0.1, 16, particles::Motion::prescribed, {0.75, -0.125}, 0.5);
  p.add(11, 2, 3.125, 0.75, 0.025, 16);
  p.theta = {0.1, -0.2, 0.3};
  p.u = {1.0 / 3, 0.75, -2.0 / 7};
  p.v = {1e-5, -0.125, 0.02};
  p.omega = {-0.5, 0.5, 1.0 / 9};
  p.fx = {0, -1.5, 0};
  p.fy = {0, 0.25, 0};
  p.torque = {0, -0.03125, 0};
  return p;
}

/// The appended raw arrays of our .vtp/.vtu by name (UInt64 byte counts).
struct Appended {
  std::string xml, blob;
  explicit Appended(const std::string& text) {
    const std::string tag = "<AppendedData encoding=\"raw\">";
    const auto at = text.find(tag);
    if (at == std::string::npos) throw std::runtime_error("no raw AppendedData");
    xml = text.substr(0, at);
    blob = text.substr(text.find('_', at + tag.size()) + 1);
  }
  template <class T>
  std::vector<T> array(const std::string& name) const {
    const std::regex re("<DataArray[^>]*Name=\"" + name + "\"[^>]*offset=\"([0-9]+)\"");
    std::smatch m;
    if (!std::regex_search(xml, m, re)) throw std::runtime_error("no array " + name);
    return at<T>(std::stoull(m[1].str()));
  }
  /// The Points array (no Name).
  std::vector<double> points() const {
    const std::regex re("<Points>\\s*<DataArray[^>]*offset=\"([0-9]+)\"");
    std::smatch m;
    if (!std::regex_search(xml, m, re)) throw std::runtime_error("no points");
    return at<double>(std::stoull(m[1].str()));
  }
  template <class T>
  std::vector<T> at(std::uint64_t offset) const {
    std::uint64_t n;
    std::memcpy(&n, blob.data() + offset, sizeof n);
    std::vector<T> r(n / sizeof(T));
    std::memcpy(r.data(), blob.data() + offset + sizeof n, n);
    return r;
  }
};

sim::Case filling_case() {
  sim::Case c;
  c.name = "po-test";
  c.nx = 16;
  c.ny = 4;
  c.length = 4;
  c.height = 1;
  c.filling = sim::Filling{};
  c.particles.given = true;
  c.particles.radius = 0.05;
  c.output.figures = false;
  return c;
}

sim::State state_of(const mesh::Grid& g, double fill) {
  sim::State s;
  s.flow.velocity.assign(2 * g.n_q2_nodes(), 0.0);
  for (int J = 0; J < g.n_q2_rows(); ++J)
    for (int I = 0; I < g.n_q2_cols(); ++I) {
      const auto x = g.q2_node_position(I, J);
      s.flow.velocity[2 * g.q2_node(I, J)] = 6 * x[1] * (1 - x[1]);
    }
  s.flow.pressure.assign(3 * g.n_elements(), 0.0);
  s.phi = concentration::project_initial_fill(g, fill);
  return s;
}

}  // namespace

TEST(ParticlesOutput, CsvHeaderAndRowsRoundTrip) {
  TempDir tmp;
  const auto p = three_particles();
  {
    io::CsvWriter csv((tmp.path() / "particles.csv").string(),
                      {"t", "id", "set", "x", "y", "u", "v", "omega", "theta", "fx", "fy", "torque"});
    io::write_particle_rows(csv, 0.5, p);
    io::write_particle_rows(csv, 0.75, p);
    csv.flush();
  }
  const auto lines = read_lines(tmp.path() / "particles.csv");
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0], "t,id,set,x,y,u,v,omega,theta,fx,fy,torque");
  EXPECT_EQ(std::string(io::particle_columns), lines[0]);
  for (int row = 0; row < 6; ++row) {
    const int i = row % 3;
    const auto v = numbers(lines[1 + row]);
    ASSERT_EQ(v.size(), 12u);
    const double expected[12] = {
        row < 3 ? 0.5 : 0.75, double(p.id[i]), double(p.set[i]), p.x[i],  p.y[i],     p.u[i], p.v[i],
        p.omega[i],           p.theta[i],      p.fx[i],          p.fy[i], p.torque[i]};
    for (int k = 0; k < 12; ++k)
      EXPECT_NEAR(v[k], expected[k], 1e-9 * std::max(1.0, std::abs(expected[k])))
          << "row " << row << " col " << k;
  }
}

TEST(ParticlesOutput, VtpHasOnePolygonPerParticleWithCellData) {
  TempDir tmp;
  const auto p = three_particles();
  const fs::path path = tmp.path() / "particles_000012.vtp";
  io::write_particles_vtp(path.string(), "po-test", 0.25, 12, p, 32);
  const Appended vtp(read_text(path));
  EXPECT_NE(vtp.xml.find("type=\"PolyData\""), std::string::npos);
  EXPECT_NE(vtp.xml.find("NumberOfPoints=\"96\""), std::string::npos);
  EXPECT_NE(vtp.xml.find("NumberOfPolys=\"3\""), std::string::npos);
  EXPECT_NE(vtp.xml.find("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">0.25<"),
            std::string::npos);
  EXPECT_NE(vtp.xml.find("Name=\"CYCLE\" NumberOfTuples=\"1\" format=\"ascii\">12<"), std::string::npos);

  EXPECT_EQ(vtp.array<std::int32_t>("id"), (std::vector<std::int32_t>{7, 8, 11}));
  EXPECT_EQ(vtp.array<std::int32_t>("set"), (std::vector<std::int32_t>{1, 1, 2}));
  const auto vel = vtp.array<double>("velocity");
  ASSERT_EQ(vel.size(), 9u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(vel[3 * i], p.u[i]);
    EXPECT_EQ(vel[3 * i + 1], p.v[i]);
    EXPECT_EQ(vel[3 * i + 2], 0.0);
  }
  EXPECT_EQ(vtp.array<double>("omega"), p.omega);
  const auto offsets = vtp.array<std::int64_t>("offsets");
  EXPECT_EQ(offsets, (std::vector<std::int64_t>{32, 64, 96}));
  const auto conn = vtp.array<std::int64_t>("connectivity");
  ASSERT_EQ(conn.size(), 96u);
  const auto pts = vtp.points();
  ASSERT_EQ(pts.size(), 3u * 96);
  for (int q = 0; q < 96; ++q) {
    const int i = q / 32;
    const auto k = conn[q];
    EXPECT_NEAR(std::hypot(pts[3 * k] - p.x[i], pts[3 * k + 1] - p.y[i]), p.radius[i], 1e-12);
  }
  // the first vertex sits at angle θ (the disc turns with the particle)
  EXPECT_NEAR(std::atan2(pts[1] - p.y[0], pts[0] - p.x[0]), p.theta[0], 1e-12);
  EXPECT_THROW(io::write_particles_vtp(path.string(), "x", 0, 0, p, 2), std::invalid_argument);
}

TEST(ParticlesOutput, WriterWritesCsvAndVtpAtEveryOutput) {
  TempDir tmp;
  const sim::Case c = filling_case();
  const mesh::Grid g(c.nx, c.ny, c.length, c.height);
  sim::State s = state_of(g, 1.0);
  s.particles = three_particles();
  const std::string out = (tmp.path() / "run").string();
  {
    io::OutputWriter w(c, g, out, nlohmann::json::object());
    w.on_output(s);
    s.step = 10;
    s.t = 0.25;
    s.particles.x[0] += 0.1;
    w.on_output(s);
    // rows reach the file at every output (flushed), before the writer is destroyed
    EXPECT_EQ(read_lines(fs::path(out) / "particles.csv").size(), 7u);
  }
  const auto lines = read_lines(fs::path(out) / "particles.csv");
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0], "t,id,set,x,y,u,v,omega,theta,fx,fy,torque");
  EXPECT_EQ(lines[4].substr(0, 13), "0.25,7,1,1.35");
  EXPECT_TRUE(fs::exists(fs::path(out) / "particles" / "particles_000000.vtp"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "particles" / "particles_000010.vtp"));
  const std::string pvd = read_text(fs::path(out) / "particles.pvd");
  EXPECT_NE(pvd.find("file=\"particles/particles_000000.vtp\""), std::string::npos);
  EXPECT_NE(pvd.find("timestep=\"0.25\" group=\"\" part=\"0\" file=\"particles/particles_000010.vtp\""),
            std::string::npos);
  // the figures' data: the contours; last_state.bin only with output.figures (false here)
  EXPECT_FALSE(fs::exists(fs::path(out) / "figures" / "last_state.bin"));
  const auto contour = read_lines(fs::path(out) / "figures" / "front_contours.csv");
  ASSERT_GT(contour.size(), 2u);
  EXPECT_EQ(contour[0], "t,x0,y0,x1,y1");
}

TEST(ParticlesOutput, HeaderOnlyCsvAndNoVtpWithoutParticles) {
  TempDir tmp;
  sim::Case c = filling_case();
  c.particles = sim::Particles{};
  const mesh::Grid g(c.nx, c.ny, c.length, c.height);
  const sim::State s = state_of(g, 1.0);
  const std::string out = (tmp.path() / "run").string();
  io::OutputWriter w(c, g, out, nlohmann::json::object());
  w.on_output(s);
  const auto lines = read_lines(fs::path(out) / "particles.csv");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "t,id,set,x,y,u,v,omega,theta,fx,fy,torque");
  EXPECT_FALSE(fs::exists(fs::path(out) / "particles.pvd"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "particles"));
}
