# expect: boundaries: ill-posed: no side has a no_slip, velocity or wetting segment
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  bottom: {type: traction_free}
  top: {type: traction_free}
  left: {type: traction_free}
  right: {type: traction_free}
