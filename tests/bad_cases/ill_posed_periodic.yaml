# expect: ill-posed with domain.periodic_x
domain: {length: 4, height: 1, periodic_x: true}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
body_force: [1, 0]
boundaries:
  bottom: {type: traction_free}
  top: {type: traction_free}
  left: {type: no_slip}
