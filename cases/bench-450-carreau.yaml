# description: benchmark (make bench): as bench-450 with the Carreau-Yasuda fluid of paper-carreau; the paper's mold at t = 8 (400 x 40, fluid up to x = 9, 450 particles of R = 0.025), 2 warm-up + 40 measured steps, no outputs
# Carreau-Yasuda (eta0 1, eta_inf 0.2, lambda 1.6, n 0.2, a 1.25). The state the paper-newtonian run reaches at t = 8, placed at random; see bench/README.md.
name: bench-450-carreau
domain: {length: 10, height: 1, periodic_x: false}
mesh: {nx: 400, ny: 40}
fluid: {model: carreau-yasuda, eta0: 1, eta_inf: 0.2, lambda: 1.6, n: 0.2, a: 1.25}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 9, dry_walls: traction_free}
particles:
  radius: 0.025
  collocation_points: 16
  random: {count: 450, region: [1, 9], seed: 1, min_gap: 0.005}
  repulsion: {enabled: false}
time: {dt: 0.0025, end: 0.105}
solver: {linear: auto, picard_tol: 1.0e-6, picard_max_iter: 50, reuse: auto}
output:
  interval: 0.105
  fields: false
  figures: false
