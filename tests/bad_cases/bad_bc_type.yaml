# expect: boundaries.right.type: must be one of no_slip, velocity, traction_free, wetting, got outflow
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  right: {type: outflow}
