# expect: time.end: 30000000 is 3000000000 steps of time.dt = 0.01; at most 1000000000 steps are allowed
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
time: {dt: 0.01, end: 30000000}
