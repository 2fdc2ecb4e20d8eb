# expect: time: duplicate key (lines 5 and 7)
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
time: {dt: 0.01, end: 1}
output: {interval: 0.5}
time: {dt: 0.02, end: 2}
