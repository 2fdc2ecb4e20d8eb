# expect: thermal.walls.biot: must be > 0 or .inf
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10, walls: {biot: 0}}
