# expect-warning: particles.injection.min_gap: 0.01 is under one element
name: w2
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 10}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
particles:
  radius: 0.2
  injection: {per_set: 1, interval: 1, min_gap: 0.01}
time: {dt: 0.01, end: 1}
