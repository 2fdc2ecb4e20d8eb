# expect: solver.phi_limiter: expected true or false, got
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
solver: {phi_limiter: clip}
