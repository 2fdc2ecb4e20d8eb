# description: a small mold filling with 4 sets of particles (the default of make run): 6 x 1, 120 x 20, t = 4.5, about a minute
# The paper's set-up at a coarser scale: 12 particles of R = 0.05 enter the buffer zone every t = 1
# (t = 0..3); the fountain flow at the front carries each set to the walls in turn.
name: quick
domain: {length: 6, height: 1, periodic_x: false}
mesh: {nx: 120, ny: 20}
fluid: {model: newtonian, viscosity: 1}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 1, dry_walls: traction_free}
particles:
  radius: 0.05
  collocation_points: 12
  injection: {per_set: 12, interval: 1, until: 3, seed: 1, same_pattern: true, min_gap: 0.05, on_overlap: skip}
time: {dt: 0.01, end: 4.5}
output:
  interval: 0.25
  fields: true
  figures: true
  checkpoint_interval: 1
  probes: [[3, 0.5], [3, 0.25]]
  lines: [{from: [3, 0], to: [3, 1], n: 21}]
