# description: steady periodic channel flow driven by a body force (Poiseuille), 80 x 20, seconds
# Exact solution: u(y) = f y (h - y) / (2 eta), v = 0, p constant; u_max = 0.125 at y = 0.5.
name: quick
domain: {length: 4, height: 1, periodic_x: true}
mesh: {nx: 80, ny: 20}
fluid: {model: newtonian, viscosity: 1}
body_force: [1, 0]
boundaries:
  bottom: {type: no_slip}
  top: {type: no_slip}
time: {end: 0}
output:
  fields: true
  figures: false
  probes: [[2, 0.5], [2, 0.25], [1, 0.1]]
  lines: [{from: [2, 0], to: [2, 1], n: 21}]
