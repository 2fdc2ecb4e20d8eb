# expect: boundaries.bottom.thermal: a segment's thermal condition needs a thermal section
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  bottom: {type: no_slip, thermal: {type: temperature, value: 0}}
