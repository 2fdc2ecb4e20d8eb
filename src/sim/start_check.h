// Whether the particles of a case can start on its mesh (docs/decisions.md, "A mesh that cannot
// hold the particles"): the rank rule of docs/method.md §2 must leave every free particle at least
// 2 collocation points, or its motion is undetermined and the run would fail at its first step.
#pragma once

#include "mesh/Grid.h"
#include "particles/ParticleSet.h"
#include "sim/Case.h"

namespace moldfill::sim {

/// Refuses (std::invalid_argument, "mesh: ...") a mesh on which the rank rule leaves a free particle
/// of P (the particles at t = 0) fewer than 2 collocation points with the walls as at the first
/// step, and mesh.ny = 1 with free particles between two walls with a velocity condition (every
/// element touches both walls). The message names the particle, the points kept and a remedy.
void check_particles_can_start(const Case& c, const mesh::Grid& grid, const particles::ParticleSet& P);

}  // namespace moldfill::sim
