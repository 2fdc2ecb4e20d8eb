# expect: particles.collocation_points: must be an integer in [3, 64] on this mesh
name: many_points
domain: {length: 4, height: 1}
mesh: {nx: 80, ny: 20}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.05
  collocation_points: 100000
  list: [{x: 2, y: 0.5}]
