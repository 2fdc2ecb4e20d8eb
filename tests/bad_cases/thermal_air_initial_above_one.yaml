# expect: thermal.air.initial: must be in [0, 1]
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10, air: {initial: 1.5}}
