# expect: particles.list[1]: overlaps particles.list[0]
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.1
  list:
    - {x: 1, y: 0.5}
    - {x: 1.15, y: 0.5}
