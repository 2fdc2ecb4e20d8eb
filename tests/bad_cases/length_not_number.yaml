# expect: domain.length: expected a number, got ten
domain: {length: ten, height: 1}
mesh: {nx: 3, ny: 2}
fluid: {model: newtonian, viscosity: 1}
