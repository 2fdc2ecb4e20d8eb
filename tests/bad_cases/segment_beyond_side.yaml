# expect: boundaries.top[0].to: the last segment must end at the side's length 4
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  top: [{from: 0, to: 5, type: no_slip}]
