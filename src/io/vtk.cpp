#include "io/vtk.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fe/Elements.h"
#include "io/output_dir.h"
#include "rheology/Viscosity.h"
#include "stokes/Solution.h"

namespace moldfill::io {

namespace {

/// VTK_BIQUADRATIC_QUAD node k is our local Q2 node kVtkToQ2[k] (see the header's drawing).
constexpr int kVtkToQ2[9] = {0, 2, 8, 6, 1, 5, 7, 3, 4};
constexpr std::uint8_t kVtkBiquadraticQuad = 28;

std::string full(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string r;
  for (const char ch : s) {
    switch (ch) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += ch;
    }
  }
  return r;
}

std::vector<double> vec3(const std::vector<double>& x, const std::vector<double>& y, double shift_x) {
  std::vector<double> r(3 * x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    r[3 * k] = x[k] - shift_x;
    r[3 * k + 1] = y[k];
    r[3 * k + 2] = 0;
  }
  return r;
}

}  // namespace

NodalFields nodal_fields(const sim::Case& c, const mesh::Grid& grid, const sim::State& s) {
  const int n_nodes = grid.n_q2_nodes(), n_el = grid.n_elements();
  if (s.flow.velocity.size() != 2 * static_cast<std::size_t>(n_nodes))
    throw std::invalid_argument("fields output: velocity has " + std::to_string(s.flow.velocity.size()) +
                                " values, the grid needs 2 × " + std::to_string(n_nodes));
  if (!s.flow.pressure.empty() && s.flow.pressure.size() != 3 * static_cast<std::size_t>(n_el))
    throw std::invalid_argument("fields output: pressure has " + std::to_string(s.flow.pressure.size()) +
                                " values, the grid needs 3 × " + std::to_string(n_el));
  const bool has_phi = !s.phi.empty();
  if (has_phi && s.phi.size() != 4 * static_cast<std::size_t>(n_el))
    throw std::invalid_argument("fields output: phi has " + std::to_string(s.phi.size()) +
                                " values, the grid needs 4 × " + std::to_string(n_el));

  // Sums of the element traces per grid node (wrapped index), then means.
  std::vector<double> sp(n_nodes, 0.0), sg(n_nodes, 0.0), se(n_nodes, 0.0), sf(n_nodes, 0.0),
      st(n_nodes, 0.0);
  const bool has_theta = !s.theta.empty();
  const thermal::ThermalSpec* thermal_spec = c.thermal && has_theta ? &*c.thermal : nullptr;
  std::vector<int> count(n_nodes, 0);
  for (int e = 0; e < n_el; ++e) {
    const int i = grid.element_i(e), j = grid.element_j(e);
    const auto nodes = grid.element_q2_nodes(e);
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) {
        const double xi = a - 1, eta = b - 1;
        const auto pv = stokes::evaluate(grid, s.flow, i, j, xi, eta);
        double phi = 1;
        if (has_phi) {
          const auto N = fe::Q1::values(xi, eta);
          phi = 0;
          for (int k = 0; k < 4; ++k) phi += N[k] * s.phi[4 * e + k];
        }
        const double g = pv.shear_rate();
        double theta = 1;
        if (has_theta) {
          const auto N = fe::Q1::values(xi, eta);
          theta = 0;
          for (int k = 0; k < 4; ++k) theta += N[k] * s.theta[4 * e + k];
        }
        const double eta_star = rheology::mixture_viscosity(
            thermal::melt_viscosity(c.fluid, g, theta, thermal_spec), c.air_viscosity, phi);
        const int n = nodes[a + 3 * b];
        st[n] += theta;
        sp[n] += pv.p;
        sg[n] += g;
        se[n] += eta_star;
        sf[n] += phi;
        ++count[n];
      }
  }

  NodalFields f;
  f.n_cols = 2 * grid.nx() + 1;
  f.n_rows = 2 * grid.ny() + 1;
  if (grid.graded()) f.ys.assign(grid.q2_row_ys().begin(), grid.q2_row_ys().end());
  const int n_points = f.n_points();
  f.u.resize(n_points);
  f.v.resize(n_points);
  f.pressure.resize(n_points);
  f.shear_rate.resize(n_points);
  f.viscosity.resize(n_points);
  if (has_phi) f.phi.resize(n_points);
  if (has_theta) f.temperature.resize(n_points);
  for (int J = 0; J < f.n_rows; ++J)
    for (int I = 0; I < f.n_cols; ++I) {
      const int p = I + f.n_cols * J, n = grid.q2_node(I, J);
      const double w = 1.0 / count[n];
      f.u[p] = s.flow.velocity[2 * n];
      f.v[p] = s.flow.velocity[2 * n + 1];
      f.pressure[p] = sp[n] * w;
      f.shear_rate[p] = sg[n] * w;
      f.viscosity[p] = se[n] * w;
      if (has_phi) f.phi[p] = sf[n] * w;
      if (has_theta) f.temperature[p] = st[n] * w;
    }
  return f;
}

void write_fields_vtu(const std::string& path, const sim::Case& c, const mesh::Grid& grid,
                      const sim::State& s) {
  const NodalFields f = nodal_fields(c, grid, s);
  const int n_points = f.n_points(), n_cells = grid.n_elements();
  const double U = c.filling ? c.filling->inlet_velocity : 0.0;

  std::vector<double> points(3 * static_cast<std::size_t>(n_points));
  for (int J = 0; J < f.n_rows; ++J)
    for (int I = 0; I < f.n_cols; ++I) {
      const auto x = grid.q2_node_position(I, J);
      const std::size_t p = I + static_cast<std::size_t>(f.n_cols) * J;
      points[3 * p] = x[0];
      points[3 * p + 1] = x[1];
      points[3 * p + 2] = 0;
    }
  std::vector<std::int64_t> connectivity(9 * static_cast<std::size_t>(n_cells)), offsets(n_cells);
  std::vector<std::uint8_t> types(n_cells, kVtkBiquadraticQuad);
  std::vector<double> pressure_mean(n_cells, 0.0);
  for (int e = 0; e < n_cells; ++e) {
    const int i = grid.element_i(e), j = grid.element_j(e);
    for (int k = 0; k < 9; ++k) {
      const int a = kVtkToQ2[k] % 3, b = kVtkToQ2[k] / 3;
      connectivity[9 * static_cast<std::size_t>(e) + k] =
          (2 * i + a) + static_cast<std::int64_t>(f.n_cols) * (2 * j + b);
    }
    offsets[e] = 9 * static_cast<std::int64_t>(e + 1);
    if (!s.flow.pressure.empty()) pressure_mean[e] = s.flow.pressure[3 * e];
  }

  VtkXmlFile x("UnstructuredGrid", s.t, s.step, c.name,
               "NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfCells=\"" +
                   std::to_string(n_cells) + "\"");
  x.tag("<PointData Vectors=\"velocity\" Scalars=\"shear_rate\">");
  x.data_array("velocity", 3, vec3(f.u, f.v, 0.0));
  x.data_array("perturbed_velocity", 3, vec3(f.u, f.v, U));
  x.data_array("pressure", 1, f.pressure);
  x.data_array("shear_rate", 1, f.shear_rate);
  x.data_array("viscosity", 1, f.viscosity);
  if (!f.phi.empty()) x.data_array("phi", 1, f.phi);
  if (!f.temperature.empty()) x.data_array("temperature", 1, f.temperature);
  x.tag("</PointData>");
  x.tag("<CellData Scalars=\"pressure_mean\">");
  x.data_array("pressure_mean", 1, pressure_mean);
  x.tag("</CellData>");
  x.points(points);
  x.tag("<Cells>");
  x.data_array("connectivity", 1, connectivity);
  x.data_array("offsets", 1, offsets);
  x.data_array("types", 1, types);
  x.tag("</Cells>");
  x.write(path);
}

VtkXmlFile::VtkXmlFile(std::string dataset_type, double t, int step, const std::string& case_name,
                       const std::string& piece_attributes)
    : dataset_type_(std::move(dataset_type)) {
  std::string& x = xml_;
  x += "<?xml version=\"1.0\"?>\n";
  x += "<VTKFile type=\"" + dataset_type_ + "\" version=\"1.0\" byte_order=\"";
  x += std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  x += "\" header_type=\"UInt64\">\n";
  x += "  <" + dataset_type_ + ">\n";
  x += "    <FieldData>\n";
  x += "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" +
       full(t) + "</DataArray>\n";
  x += "      <DataArray type=\"Int32\" Name=\"CYCLE\" NumberOfTuples=\"1\" format=\"ascii\">" +
       std::to_string(step) + "</DataArray>\n";
  // VTK's ASCII string arrays: the characters as integer codes, each string ended by 0.
  x += "      <DataArray type=\"String\" Name=\"CaseName\" NumberOfTuples=\"1\" format=\"ascii\">";
  for (const unsigned char ch : case_name) x += std::to_string(static_cast<int>(ch)) + " ";
  x += "0</DataArray>\n";
  x += "    </FieldData>\n";
  x += "    <Piece " + piece_attributes + ">\n";
}

void VtkXmlFile::tag(const std::string& tag) { xml_ += "      " + tag + "\n"; }

void VtkXmlFile::points(const std::vector<double>& xyz) {
  tag("<Points>");
  data_array("", 3, xyz);
  tag("</Points>");
}

void VtkXmlFile::add_array(const char* type, const std::string& name, int n_components, const void* data,
                           std::uint64_t n_bytes) {
  const std::uint64_t offset = appended_.size();
  appended_.append(reinterpret_cast<const char*>(&n_bytes), sizeof n_bytes);
  if (n_bytes) appended_.append(static_cast<const char*>(data), n_bytes);
  xml_ += "        <DataArray type=\"" + std::string(type) + "\"";
  if (!name.empty()) xml_ += " Name=\"" + name + "\"";
  xml_ += " NumberOfComponents=\"" + std::to_string(n_components) + "\" format=\"appended\" offset=\"" +
          std::to_string(offset) + "\"/>\n";
}

void VtkXmlFile::write(const std::string& path) const {
  write_file_atomically(path, xml_ + "    </Piece>\n  </" + dataset_type_ +
                                  ">\n  <AppendedData encoding=\"raw\">\n   _" + appended_ +
                                  "\n  </AppendedData>\n</VTKFile>\n");
}

void write_file_atomically(const std::string& path, const std::string& text) {
  record_output(path);
  const std::string tmp = path + ".tmp";
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open '" + tmp + "' for writing: " + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      const int err = errno;
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("writing '" + tmp +
                               "' failed: " + (err ? std::strerror(err) : "unknown error"));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

PvdCollection::PvdCollection(std::string path, bool append) : path_(std::move(path)) {
  if (!append) return;
  std::ifstream in(path_);
  if (!in) return;
  // Reads back the entries this class writes (one <DataSet .../> per line).
  const std::regex dataset(R"re(<DataSet\s+timestep="([^"]*)"[^>]*\sfile="([^"]*)")re");
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, dataset)) entries_.push_back({std::stod(m[1].str()), m[2].str()});
  }
}

void PvdCollection::add(double t, const std::string& file) {
  std::erase_if(entries_, [&](const Entry& en) { return en.file == file || en.t > t; });
  entries_.push_back({t, file});
  write();
}

void PvdCollection::drop_from(double threshold) {
  const auto n = entries_.size();
  const auto dir = std::filesystem::path(path_).parent_path();
  std::erase_if(entries_, [&](const Entry& en) {
    if (en.t < threshold) return false;
    const std::filesystem::path f(en.file);
    std::error_code ec;  // a file already gone is no error; only files below the .pvd's directory
    if (f.is_relative() && std::find(f.begin(), f.end(), "..") == f.end())
      std::filesystem::remove(dir / f, ec);
    return true;
  });
  if (entries_.size() != n) write();
}

void PvdCollection::write() const {
  std::string x = "<?xml version=\"1.0\"?>\n";
  x += "<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& en : entries_)
    x += "    <DataSet timestep=\"" + full(en.t) + "\" group=\"\" part=\"0\" file=\"" + xml_escape(en.file) +
         "\"/>\n";
  x += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path_, x);
}

}  // namespace moldfill::io
