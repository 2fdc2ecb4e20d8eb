# expect: mesh: mesh.ny = 1 with free particles: every element touches both walls
name: flat
domain: {length: 4, height: 1}
mesh: {nx: 80, ny: 1}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
particles:
  radius: 0.05
  injection: {per_set: 5, interval: 0.5, until: 1, seed: 1, min_gap: 0.05}
time: {dt: 0.01, end: 1}
