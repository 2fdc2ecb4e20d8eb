# expect: mesh.nz: unknown key; allowed keys of mesh: nx, ny
name: bad
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4, nz: 2}
fluid: {model: newtonian, viscosity: 1}
