# expect: boundaries.bottom.value: only allowed with type velocity
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  bottom: {type: no_slip, value: [1, 0]}
