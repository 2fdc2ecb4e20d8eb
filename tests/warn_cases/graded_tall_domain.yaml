# expect-warning: mesh.wall_cell: the centre row (4.986e+07 high) is coarser than h_x = domain.length / mesh.nx = 0.5: graded rows take resolution from the core; no mesh.ny does with mesh.wall_cell = 1 > h_x; make the wall row finer than h_x
# a tall domain whose wall row is coarser than h_x: no number of rows brings the core within h_x, and the warning says so
name: graded-tall-domain
domain: {length: 4, height: 1e8}
mesh: {nx: 8, ny: 8, wall_cell: 1}
fluid: {model: newtonian, viscosity: 1}
