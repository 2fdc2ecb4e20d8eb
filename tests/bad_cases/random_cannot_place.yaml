# expect: particles.random: could place only
name: bad-place
domain: {length: 2, height: 1}
mesh: {nx: 20, ny: 10}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.1
  random: {count: 24, region: [0, 2], seed: 1, min_gap: 0.05}
