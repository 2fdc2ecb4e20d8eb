# expect: meshes: unknown key; allowed top-level keys
name: bad
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
meshes: {nx: 1}
