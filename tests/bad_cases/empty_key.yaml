# expect: (top level): the key at line 6, column 1 is empty
name: ek
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
: :
