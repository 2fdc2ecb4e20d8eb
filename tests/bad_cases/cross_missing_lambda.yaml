# expect: fluid.lambda: required for model cross
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: cross, eta0: 1, n: 0.5}
