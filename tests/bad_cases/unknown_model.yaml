# expect: fluid.model: must be one of newtonian, carreau-yasuda, cross, power-law, got bingham
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: bingham, viscosity: 1}
