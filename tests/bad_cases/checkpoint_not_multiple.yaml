# expect: output.checkpoint_interval: must be a whole multiple of time.dt
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
time: {dt: 0.0025, end: 8}
output: {interval: 0.5, checkpoint_interval: 0.001}
