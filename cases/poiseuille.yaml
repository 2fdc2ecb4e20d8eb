# description: steady Poiseuille flow in a periodic channel (body force 8, u_max = 1), 40 x 20
# A parabolic inlet profile is not expressible as piecewise-constant boundary segments, so the flow
# is driven by a uniform body force in a periodic channel. Exact: u(y) = 4 y (1 - y), v = 0.
name: poiseuille
domain: {length: 2, height: 1, periodic_x: true}
mesh: {nx: 40, ny: 20}
fluid: {model: newtonian, viscosity: 1}
body_force: [8, 0]
boundaries:
  bottom: {type: no_slip}
  top: {type: no_slip}
time: {end: 0}
output:
  figures: false
  probes: [[1, 0.5], [1, 0.25], [1, 0.75]]
  lines: [{from: [1, 0], to: [1, 1], n: 41}, {from: [0, 0.5], to: [2, 0.5], n: 21}]
