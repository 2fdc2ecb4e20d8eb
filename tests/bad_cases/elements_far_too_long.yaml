# expect: mesh: particle 0 (radius 0.05) keeps only 1 of its 8 collocation points after the rank rule
name: far_too_long
domain: {length: 1.0e+30, height: 1}
mesh: {nx: 40, ny: 20}
fluid: {model: newtonian, viscosity: 1}
particles:
  radius: 0.05
  list: [{x: 5.0e+29, y: 0.5}]
