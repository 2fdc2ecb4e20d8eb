# expect: boundaries.top.thermal.type: must be one of
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10}
boundaries:
  top: {type: no_slip, thermal: {type: adiabatic}}
