# expect: output.probes[1]: point (5, 0.5) is outside the domain [0, 4] x [0, 1]
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
output: {probes: [[1, 0.5], [5, 0.5]]}
