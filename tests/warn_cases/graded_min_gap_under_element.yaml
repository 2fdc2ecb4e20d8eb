# expect-warning: particles.random.min_gap: 0.005 is under one element (0.0247914): particles start closer than the mesh resolves
name: graded_min_gap
domain: {length: 4, height: 1}
mesh: {nx: 160, ny: 74, wall_cell: 0.00625}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.025
  random: {count: 20, region: [1, 3], seed: 1, min_gap: 0.005}
