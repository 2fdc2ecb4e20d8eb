#include "io/particles_output.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "io/vtk.h"

namespace moldfill::io {

void write_particle_rows(CsvWriter& csv, double t, const particles::ParticleSet& p,
                         const std::vector<double>* temperature) {
  for (int i = 0; i < p.size(); ++i) {
    if (!temperature) {
      csv.row({t, p.id[i], p.set[i], p.x[i], p.y[i], p.u[i], p.v[i], p.omega[i], p.theta[i], p.fx[i], p.fy[i],
               p.torque[i]});
      continue;
    }
    csv.row({t, p.id[i], p.set[i], p.x[i], p.y[i], p.u[i], p.v[i], p.omega[i], p.theta[i], p.fx[i], p.fy[i],
             p.torque[i], (*temperature)[i]});
  }
}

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
    const auto shape = p.shape(i);
    for (int k = 0; k < n_sides; ++k) {
      const auto off = shape.outline_point(p.theta[i], n_sides, k);
      const std::size_t q = static_cast<std::size_t>(i) * n_sides + k;
      points[3 * q] = p.x[i] + off[0];
      points[3 * q + 1] = p.y[i] + off[1];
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

  VtkXmlFile x("PolyData", t, step, case_name,
               "NumberOfPoints=\"" + std::to_string(n_points) +
                   "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
                   std::to_string(n) + "\"");
  x.tag("<CellData Scalars=\"set\" Vectors=\"velocity\">");
  x.data_array("id", 1, id);
  x.data_array("set", 1, set);
  x.data_array("velocity", 3, velocity);
  x.data_array("omega", 1, p.omega);
  x.data_array("radius", 1, p.radius);
  x.data_array("theta", 1, p.theta);
  x.tag("</CellData>");
  x.points(points);
  x.tag("<Polys>");
  x.data_array("connectivity", 1, connectivity);
  x.data_array("offsets", 1, offsets);
  x.tag("</Polys>");
  x.write(path);
}

}  // namespace moldfill::io
