# expect: particles.injection.interval: 42949673.06 is 4294967306 steps of time.dt = 0.01; at most 1000000000 steps are allowed
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling: {}
time: {dt: 0.01, end: 1}
particles:
  radius: 0.05
  injection: {per_set: 5, interval: 42949673.06}
