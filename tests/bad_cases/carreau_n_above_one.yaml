# expect: fluid.n: must be in (0, 1]
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: carreau-yasuda, eta0: 1, eta_inf: 0.2, lambda: 1.6, n: 1.5, a: 1.25}
