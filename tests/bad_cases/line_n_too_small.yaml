# expect: output.lines[0].n: must be an integer in [2, 1000000], got 1
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
output: {lines: [{from: [1, 0], to: [1, 1], n: 1}]}
