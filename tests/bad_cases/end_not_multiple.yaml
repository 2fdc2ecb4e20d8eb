# expect: time.end: must be a whole multiple of time.dt = 0.3
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
time: {dt: 0.3, end: 1}
