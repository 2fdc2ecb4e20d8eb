# expect-warning: mesh.wall_cell: rows of aspect ratio 25 (h_x / wall row) exceed 16
name: thin_wall_rows
domain: {length: 2, height: 1}
mesh: {nx: 40, ny: 80, wall_cell: 0.002}
fluid: {model: newtonian, viscosity: 1}
