# description: the paper's Newtonian filling case with a hot melt entering a cold mold and freezing against the walls (docs/thermal.md): paper-newtonian's numerics, Pe = 2000, Br = 0.22, b = 3.6, frozen below θ = 0.3, t = 8
# A filled polypropylene (ρ = 1200 kg/m³, c = 2000 J/(kg K), k = 0.24 W/(m K), η0 = 1000 Pa s at
# T_melt = 230 °C) injected at U = 0.1 m/s into a 2 mm gap of a steel mold at T_wall = 40 °C, no flow
# below 97 °C; glass particles (k = 0.96 W/(m K), ρc = 2.1 MJ/(m³ K)). The numbers: docs/decisions.md
# "paper-thermal: the melt and the mold".
name: paper-thermal
domain: {length: 10, height: 1, periodic_x: false}
mesh: {nx: 400, ny: 82, wall_cell: 0.005}   # paper-newtonian's graded rows: the skin spans several wall rows
fluid: {model: newtonian, viscosity: 1}
air: {viscosity: 1.0e-3}
filling: {inlet_velocity: 1, buffer_length: 1, initial_fill_length: 1, dry_walls: traction_free}
particles:
  radius: 0.025
  collocation_points: 8
  lubrication: {enabled: true, cutoff: 0.15}
  injection: {per_set: 50, interval: 1, until: 8, seed: 1, same_pattern: true, min_gap: 0.005, on_overlap: skip}
  repulsion: {enabled: false}
thermal:
  peclet: 2000          # U H / κ = 0.1 m/s × 2 mm / 1.0e-7 m²/s
  brinkman: 0.22        # η0 U² / (k ΔT) = 1000 × 0.01 / (0.24 × 190)
  walls: {biot: .inf}   # the steel mold holds its temperature
  dry_walls: insulated
  air: {conductivity: 0.1, capacity: 1.0e-3, initial: 0}
  particles: {conductivity: 4, capacity: 0.88}
  shift: {model: exponential, b: 3.6}                    # E_a ΔT / (R T_melt²), E_a = 40 kJ/mol
  no_flow: {temperature: 0.3, viscosity_ratio: 1.0e4}   # (97 − 40) / (230 − 40)
time: {dt: 0.0025, end: 8}
solver: {linear: auto, picard_tol: 1.0e-6, picard_max_iter: 50, reuse: auto}
output:
  interval: 0.25
  fields: true
  figures: true
  checkpoint_interval: 1
  probes: [[5, 0.5], [5, 0.25]]
  lines: [{from: [5, 0], to: [5, 1], n: 41}]
