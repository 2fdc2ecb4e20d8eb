# expect: mesh.nx: duplicate key (twice on line 3)
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4, nx: 9}
fluid: {model: newtonian, viscosity: 1}
