# expect: mesh.wall_cell: mesh.ny = 2 has no row between the wall rows to grow
name: two_rows
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 2, wall_cell: 0.25}
fluid: {model: newtonian, viscosity: 1}
