# expect: fluid.shear_rate_min: must be > 0, got 0
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: power-law, k: 1, n: 0.5, shear_rate_min: 0}
