# expect: solver.picard_max_iter: must be an integer >= 1, got 0
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
solver: {picard_max_iter: 0}
