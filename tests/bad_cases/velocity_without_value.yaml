# expect: boundaries.left.value: required for type velocity
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  left: {type: velocity}
