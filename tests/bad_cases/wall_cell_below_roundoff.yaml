# expect: mesh.wall_cell: must be at least domain.height × 1e-09 = 1e+11
# a wall row below the height's round-off: the upper rows' edges (height - y) would make rows of height 0
name: wall-cell-below-roundoff
domain: {length: 20, height: 1e20}
mesh: {nx: 8, ny: 82, wall_cell: 0.005}
fluid: {model: newtonian, viscosity: 1}
