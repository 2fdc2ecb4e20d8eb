# expect: particles.list[0]: particle at (1, 0.05) with radius 0.1 is not inside the domain clear of the walls
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.1
  list: [{x: 1, y: 0.05}]
