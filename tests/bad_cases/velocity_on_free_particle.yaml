# expect: particles.list[0].velocity: only allowed with motion: prescribed
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
particles:
  list: [{x: 1, y: 0.5, velocity: [1, 0]}]
