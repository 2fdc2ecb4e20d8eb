# expect: particles.injection: needs a filling section
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
particles:
  injection: {per_set: 5, interval: 1}
