# expect: particles.collocation_points: must be an integer in [3, 64] on this mesh
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
particles: {collocation_points: 2}
