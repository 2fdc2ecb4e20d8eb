# expect-warning: particles.collocation_points: 8 is fewer than the about 13 elements
name: w4
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 10}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.2
  collocation_points: 8
  list: [{x: 1, y: 0.5}]
