# expect: mesh: required key is missing
domain: {length: 4, height: 1}
fluid: {model: newtonian, viscosity: 1}
