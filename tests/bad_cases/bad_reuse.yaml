# expect: solver.reuse: must be one of auto, none, got always
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
solver: {reuse: always}
