# expect: time.dt: must be > 0, got -0.1
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
time: {dt: -0.1, end: 1}
