# expect-warning: time.dt: 0.01 gives a CFL number U dt / h = 1e+299 > 0.4
name: w6
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 10}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1.0e+300, buffer_length: 1}
time: {dt: 0.01, end: 0.1}
