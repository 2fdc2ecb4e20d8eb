# expect: fluid.viscosity: must be > 0, got -1
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: -1}
