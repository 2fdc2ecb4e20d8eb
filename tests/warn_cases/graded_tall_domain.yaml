# expect-warning: mesh.wall_cell: the centre row
# a tall domain of thin wall rows: the ny that would bring the centre row to h_x exceeds an int (it is capped, not overflowed)
name: graded-tall-domain
domain: {length: 4, height: 1e8}
mesh: {nx: 8, ny: 8, wall_cell: 1}
fluid: {model: newtonian, viscosity: 1}
