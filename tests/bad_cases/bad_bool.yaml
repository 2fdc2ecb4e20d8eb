# expect: domain.periodic_x: expected true or false, got maybe
domain: {length: 4, height: 1, periodic_x: maybe}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
