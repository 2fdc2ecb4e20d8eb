# description: a small non-isothermal filling with particles: quick's mold (6 x 1, 120 x 20) with a hot melt entering a cold mold, viscous heating and a temperature-dependent viscosity, t = 3, under two minutes
# The melt enters at θ = 1 and meets walls at θ = 0 (Pe = 100, Br = 0.5, a_T = exp(−2 (θ − 1)));
# 12 particles of R = 0.05 (twice the melt's conductivity, 0.8 of its capacity) every t = 1.
name: thermal-quick
domain: {length: 6, height: 1, periodic_x: false}
mesh: {nx: 120, ny: 20}
fluid: {model: newtonian, viscosity: 1}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 1, dry_walls: traction_free}
particles:
  radius: 0.05
  collocation_points: 12
  injection: {per_set: 12, interval: 1, until: 2, seed: 1, same_pattern: true, min_gap: 0.05, on_overlap: skip}
thermal:
  peclet: 100
  brinkman: 0.5
  walls: {biot: .inf}
  dry_walls: insulated
  air: {conductivity: 0.1, capacity: 1.0e-3, initial: 0}
  particles: {conductivity: 2, capacity: 0.8}
  shift: {model: exponential, b: 2}
time: {dt: 0.01, end: 3}
output:
  interval: 0.25
  fields: true
  figures: true
  checkpoint_interval: 1
  probes: [[3, 0.5], [3, 0.25]]
  lines: [{from: [2, 0], to: [2, 1], n: 21}]
