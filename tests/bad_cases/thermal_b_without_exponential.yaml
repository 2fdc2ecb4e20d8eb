# expect: thermal.shift.b: only allowed with model exponential
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10, shift: {model: none, b: 2}}
