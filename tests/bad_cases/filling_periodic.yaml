# expect: filling: cannot be combined with domain.periodic_x
domain: {length: 4, height: 1, periodic_x: true}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
