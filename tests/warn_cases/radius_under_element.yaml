# expect-warning: particles.radius: 0.05 is under one element
name: w1
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 10}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.05
  list: [{x: 1, y: 0.5}]
