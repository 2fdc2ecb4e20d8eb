# expect: line 3, column 21: YAML syntax error: illegal flow end
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}}
fluid: {model: newtonian, viscosity: 1}
