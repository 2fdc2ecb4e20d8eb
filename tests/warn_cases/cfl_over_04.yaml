# expect-warning: time.dt: 0.05 gives a CFL number U dt / h = 0.5 > 0.4
name: w3
domain: {length: 4, height: 1}
mesh: {nx: 40, ny: 10}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
time: {dt: 0.05, end: 1}
