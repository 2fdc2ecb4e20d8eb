// Particle output of a run (docs/method.md §5): particles.csv rows and particles.pvd + particles/*.vtp.
//
// particles.csv: `t,id,set,x,y,u,v,omega,theta,fx,fy,torque`, one row per particle per output
// time, in the order of the ParticleSet (numbers as every CSV of the run, io/csv.h).
//
// particles_NNNNNN.vtp (NNNNNN = step, as the fields): a VTK PolyData with each particle as one
// polygon (a regular n-gon inscribed in its circle, vertex k at angle θ_i + 2πk/n, so the disc
// visibly turns with Θ_i). Cell data: id, set (Int32), velocity (U_i, V_i, 0), omega, radius,
// theta (Float64). Field data: TimeValue (t), CYCLE (step), CaseName (string). Encoding as the
// .vtu (io/vtk.h): appended raw binary, UInt64 byte counts, host byte order, Int64 connectivity.
#pragma once

#include <string>

#include "io/csv.h"
#include "particles/ParticleSet.h"

namespace moldfill::io {

/// The header of particles.csv.
inline constexpr const char* particle_columns = "t,id,set,x,y,u,v,omega,theta,fx,fy,torque";

/// Sides of the polygon that draws a particle in the .vtp.
inline constexpr int particle_polygon_sides = 32;

/// Appends one row per particle of p at time t to csv (the particles.csv layout); no flush.
/// With temperature (thermal runs): one more cell per row, the disk's mean θ (column `temperature`).
void write_particle_rows(CsvWriter& csv, double t, const particles::ParticleSet& p,
                         const std::vector<double>* temperature = nullptr);

/// Writes the .vtp of p to path (through a temporary file renamed into place).
/// @param[in] n_sides  sides of each particle's polygon (>= 3)
/// @throws std::invalid_argument for n_sides < 3, std::runtime_error when it cannot be written.
void write_particles_vtp(const std::string& path, const std::string& case_name, double t, int step,
                         const particles::ParticleSet& p, int n_sides = particle_polygon_sides);

}  // namespace moldfill::io
