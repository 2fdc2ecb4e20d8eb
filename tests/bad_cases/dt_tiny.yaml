# expect: steps of time.dt = 1e-300; at most 1000000000 steps are allowed
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
time: {dt: 1.0e-300, end: 1}
