# expect: mesh.wall_cell: must be <= domain.height / mesh.ny = 0.125 (graded rows are finer at the walls
name: coarse_wall_cell
domain: {length: 4, height: 1}
mesh: {nx: 32, ny: 8, wall_cell: 0.2}
fluid: {model: newtonian, viscosity: 1}
