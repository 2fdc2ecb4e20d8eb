# expect: net outflow
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  bottom: {type: no_slip}
  top: {type: no_slip}
  left: {type: velocity, value: [1, 0]}
  right: [{to: 0.5, type: velocity, value: [1, 0]}, {from: 0.5, type: no_slip}]
