# expect-warning: particles.collocation_points: 32 points on a ring of radius 0.1 are more than the velocity of 0.1-wide elements can hold apart
name: w5
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 10}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.1
  collocation_points: 32
  list: [{x: 1, y: 0.5}]
