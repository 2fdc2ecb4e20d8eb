# expect: particles.injection.per_set: 5000 particles of radius 0.025
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
time: {dt: 0.01, end: 1}
particles:
  injection: {per_set: 5000, interval: 1}
