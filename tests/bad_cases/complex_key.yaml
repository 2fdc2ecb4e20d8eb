# expect: domain: the key [1, 2] at line 5, column 5 is not a plain name; allowed keys of domain: length, height, periodic_x
name: ck
mesh: {nx: 8, ny: 4}
domain:
  ? [1, 2]
  : 3
fluid: {model: newtonian, viscosity: 1}
