# expect: fluid.eta0: not a key of model newtonian
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1, eta0: 2}
