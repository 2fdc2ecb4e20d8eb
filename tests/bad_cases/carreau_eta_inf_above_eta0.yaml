# expect: fluid.eta_inf: must be in [0, eta0]
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: carreau-yasuda, eta0: 1, eta_inf: 2, lambda: 1.6, n: 0.5, a: 1.25}
