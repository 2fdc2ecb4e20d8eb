# description: benchmark (make bench): bench-450 on the paper cases' near-wall numerics (400 x 82 graded rows, 8 points, lubrication below 0.15 R; docs/decisions.md), fluid up to x = 9, 450 particles of R = 0.025, 2 warm-up + 40 measured steps, no outputs
# Newtonian. The state the paper-newtonian run reaches at t = 8, placed at random; see bench/README.md.
name: bench-450-walls
domain: {length: 10, height: 1, periodic_x: false}
mesh: {nx: 400, ny: 82, wall_cell: 0.005}
fluid: {model: newtonian, viscosity: 1}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 9, dry_walls: traction_free}
particles:
  radius: 0.025
  collocation_points: 8
  lubrication: {enabled: true, cutoff: 0.15}
  random: {count: 450, region: [1, 9], seed: 1, min_gap: 0.005}
  repulsion: {enabled: false}
time: {dt: 0.0025, end: 0.105}
solver: {linear: auto, picard_tol: 1.0e-6, picard_max_iter: 50, reuse: auto}
output:
  interval: 0.105
  fields: false
  figures: false
