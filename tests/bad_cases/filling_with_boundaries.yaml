# expect: boundaries: cannot be given together with filling
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
boundaries:
  bottom: {type: no_slip}
