# expect: mesh.ny: expected an integer, got 2.5
domain: {length: 4, height: 1}
mesh: {nx: 3, ny: 2.5}
fluid: {model: newtonian, viscosity: 1}
