# expect: mesh.nx: must be an integer >= 1, got -3
domain: {length: 4, height: 1}
mesh: {nx: -3, ny: 4}
fluid: {model: newtonian, viscosity: 1}
