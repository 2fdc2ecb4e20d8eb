# description: the longer mold of the Newtonian paper case: L = 20, 800 x 82 graded rows (the paper case's element size), 17 sets of 50 particles every 1 until t = 16, t = 16
name: paper-long-newtonian
domain: {length: 20, height: 1, periodic_x: false}
mesh: {nx: 800, ny: 82, wall_cell: 0.005}   # graded rows: docs/decisions.md "The paper cases' numerics"
fluid: {model: newtonian, viscosity: 1}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 1, dry_walls: traction_free}
particles:
  radius: 0.025
  collocation_points: 8
  lubrication: {enabled: true, cutoff: 0.15}
  injection: {per_set: 50, interval: 1, until: 16, seed: 1, same_pattern: true, min_gap: 0.005, on_overlap: skip}
  repulsion: {enabled: false}
time: {dt: 0.0025, end: 16}
solver: {linear: auto, picard_tol: 1.0e-6, picard_max_iter: 50, reuse: auto}
output:
  interval: 0.25
  fields: true
  figures: true
  checkpoint_interval: 1
  probes: [[5, 0.5], [5, 0.25]]
  lines: [{from: [5, 0], to: [5, 1], n: 41}]
