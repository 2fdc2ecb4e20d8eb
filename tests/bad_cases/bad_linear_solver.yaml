# expect: solver.linear: must be one of auto, mumps, umfpack, got pardiso
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
solver: {linear: pardiso}
