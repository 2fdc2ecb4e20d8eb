# expect-warning: mesh.wall_cell: the centre row (0.1542 high) is coarser than h_x = domain.length / mesh.nx = 0.025: graded rows take resolution from the core; mesh.ny = 74 keeps it within h_x
name: coarse_core
domain: {length: 2, height: 1}
mesh: {nx: 80, ny: 20, wall_cell: 0.00625}
fluid: {model: newtonian, viscosity: 1}
