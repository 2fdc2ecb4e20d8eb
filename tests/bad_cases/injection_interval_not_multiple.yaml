# expect: particles.injection.interval: must be a whole multiple of time.dt
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling: {}
time: {dt: 0.3, end: 3}
particles:
  injection: {per_set: 5, interval: 1}
