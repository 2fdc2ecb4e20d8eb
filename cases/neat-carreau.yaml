# description: the paper's mold without particles (docs/method.md §6): Carreau-Yasuda, 400 x 82 graded rows (the paper cases' mesh), dt = 0.0025, t = 8
name: neat-carreau
domain: {length: 10, height: 1, periodic_x: false}
mesh: {nx: 400, ny: 82, wall_cell: 0.005}   # the paper cases' graded rows, so that the shear-rate ratio compares one mesh
fluid: {model: carreau-yasuda, eta0: 1, eta_inf: 0.2, lambda: 1.6, n: 0.2, a: 1.25}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 1, dry_walls: traction_free}
time: {dt: 0.0025, end: 8}
solver: {linear: auto, picard_tol: 1.0e-6, picard_max_iter: 50, reuse: auto}
output:
  interval: 0.25
  fields: true
  figures: true
  checkpoint_interval: 1
  probes: [[5, 0.5], [5, 0.25]]
  lines: [{from: [5, 0], to: [5, 1], n: 41}]
