# expect: thermal.peclet: required key is missing
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {brinkman: 1}
