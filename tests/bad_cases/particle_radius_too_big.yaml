# expect: particles.radius: must satisfy 2 R < domain.height = 1, got 0.5
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
particles: {radius: 0.5}
