# resolved case: every key with its value (moldfill check)
name: paper-long-carreau
domain: {length: 20, height: 1, periodic_x: false}
mesh: {nx: 800, ny: 82, wall_cell: 0.005}
# graded rows: ratio 1.04007, rows from 0.005 at the walls to 0.0240712 at the centre line, h_x = 0.025, worst aspect ratio 5 (h_x / wall row)
fluid: {model: carreau-yasuda, eta0: 1, eta_inf: 0.2, lambda: 1.6, n: 0.2, a: 1.25}
air: {viscosity: 0.001}
body_force: [0, 0]
filling:
  inlet_velocity: 1
  buffer_length: 1
  initial_fill_length: 1
  dry_walls: traction_free
# boundaries: implied by filling (docs/method.md §1):
#  bottom: [{from: 0, to: 1, type: velocity, value: [1, 0]}, {from: 1, to: 20, type: wetting}]
#  top: [{from: 0, to: 1, type: velocity, value: [1, 0]}, {from: 1, to: 20, type: wetting}]
#  left: {type: velocity, value: [1, 0]}
#  right: {type: traction_free}
particles:
  radius: 0.025
  collocation_points: 8
  # collocation_retraction: default, alpha(R / h_x, M) as measured (docs/decisions.md): 0.0706 for R = 0.025, M = 8
  injection: {per_set: 50, interval: 1, until: 16, seed: 113532184, same_pattern: true, min_gap: 0.005, on_overlap: skip}
  repulsion: {enabled: false, range: 0, strength: 0}
  lubrication: {enabled: true, cutoff: 0.15}
  list: []
# thermal: none (isothermal)
time: {dt: 0.0025, end: 16}
solver: {linear: auto, picard_tol: 1e-06, picard_max_iter: 50, reuse: auto, phi_limiter: true, energy: auto}
output:
  interval: 0.25
  fields: false
  figures: true
  checkpoint_interval: 1
  probes: [[5, 0.5], [5, 0.25]]
  lines:
    - {from: [5, 0], to: [5, 1], n: 41}
