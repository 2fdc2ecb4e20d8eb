# expect: line 6, column 1: YAML syntax error
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
output: {probes: [[1, 0.5]
