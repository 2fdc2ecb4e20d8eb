#include "io/particles_output.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "io/vtk.h"

namespace moldfill::io {

void write_particle_rows(CsvWriter& csv, double t, const particles::ParticleSet& p) {
  for (int i = 0; i < p.size(); ++i)
    csv.row({t, p.id[i], p.set[i], p.x[i], p.y[i], p.u[i], p.v[i], p.omega[i], p.theta[i], p.fx[i], p.fy[i],
             p.torque[i]});
}

namespace {

std::string full(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The appended raw block: each array is a UInt64 byte count followed by its bytes.
class Appended {
 public:
  template <class T>
  std::uint64_t add(const std::vector<T>& data) {
    const std::uint64_t offset = blob_.size();
    const std::uint64_t n_bytes = data.size() * sizeof(T);
    blob_.append(reinterpret_cast<const char*>(&n_bytes), sizeof n_bytes);
    if (n_bytes) blob_.append(reinterpret_cast<const char*>(data.data()), n_bytes);
    return offset;
  }
  const std::string& bytes() const { return blob_; }

 private:
  std::string blob_;
};

std::string data_array(const char* type, const std::string& name, int n_components, std::uint64_t offset) {
  std::string r = "        <DataArray type=\"" + std::string(type) + "\"";
  if (!name.empty()) r += " Name=\"" + name + "\"";
  r += " NumberOfComponents=\"" + std::to_string(n_components) + "\" format=\"appended\" offset=\"" +
       std::to_string(offset) + "\"/>\n";
  return r;
}

}  // namespace

void write_particles_vtp(const std::string& path, const std::string& case_name, double t, int step,
                         const particles::ParticleSet& p, int n_sides) {
  if (n_sides < 3)
    throw std::invalid_argument("particles .vtp: a polygon needs at least 3 sides, got " +
                                std::to_string(n_sides));
  const int n = p.size();
  const std::size_t n_points = static_cast<std::size_t>(n) * n_sides;
  std::vector<double> points(3 * n_points), velocity(3 * static_cast<std::size_t>(n));
  std::vector<std::int64_t> connectivity(n_points), offsets(n);
  std::vector<std::int32_t> id(n), set(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n_sides; ++k) {
      const double a = p.theta[i] + 2 * M_PI * k / n_sides;
      const std::size_t q = static_cast<std::size_t>(i) * n_sides + k;
      points[3 * q] = p.x[i] + p.radius[i] * std::cos(a);
      points[3 * q + 1] = p.y[i] + p.radius[i] * std::sin(a);
      points[3 * q + 2] = 0;
      connectivity[q] = static_cast<std::int64_t>(q);
    }
    offsets[i] = static_cast<std::int64_t>(i + 1) * n_sides;
    id[i] = p.id[i];
    set[i] = p.set[i];
    velocity[3 * i] = p.u[i];
    velocity[3 * i + 1] = p.v[i];
    velocity[3 * i + 2] = 0;
  }

  Appended ap;
  std::string x;
  x += "<?xml version=\"1.0\"?>\n";
  x += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"";
  x += std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  x += "\" header_type=\"UInt64\">\n";
  x += "  <PolyData>\n";
  x += "    <FieldData>\n";
  x += "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" +
       full(t) + "</DataArray>\n";
  x += "      <DataArray type=\"Int32\" Name=\"CYCLE\" NumberOfTuples=\"1\" format=\"ascii\">" +
       std::to_string(step) + "</DataArray>\n";
  x += "      <DataArray type=\"String\" Name=\"CaseName\" NumberOfTuples=\"1\" format=\"ascii\">";
  for (const unsigned char ch : case_name) x += std::to_string(static_cast<int>(ch)) + " ";
  x += "0</DataArray>\n";
  x += "    </FieldData>\n";
  x += "    <Piece NumberOfPoints=\"" + std::to_string(n_points) +
       "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
       std::to_string(n) + "\">\n";
  x += "      <CellData Scalars=\"set\" Vectors=\"velocity\">\n";
  x += data_array("Int32", "id", 1, ap.add(id));
  x += data_array("Int32", "set", 1, ap.add(set));
  x += data_array("Float64", "velocity", 3, ap.add(velocity));
  x += data_array("Float64", "omega", 1, ap.add(p.omega));
  x += data_array("Float64", "radius", 1, ap.add(p.radius));
  x += data_array("Float64", "theta", 1, ap.add(p.theta));
  x += "      </CellData>\n";
  x += "      <Points>\n";
  x += data_array("Float64", "", 3, ap.add(points));
  x += "      </Points>\n";
  x += "      <Polys>\n";
  x += data_array("Int64", "connectivity", 1, ap.add(connectivity));
  x += data_array("Int64", "offsets", 1, ap.add(offsets));
  x += "      </Polys>\n";
  x += "    </Piece>\n";
  x += "  </PolyData>\n";
  x += "  <AppendedData encoding=\"raw\">\n   _";
  x += ap.bytes();
  x += "\n  </AppendedData>\n";
  x += "</VTKFile>\n";
  write_file_atomically(path, x);
}

}  // namespace moldfill::io
