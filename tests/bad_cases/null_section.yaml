# expect: filling: expected a mapping {key: value, ...}, got null (no value) (write {} for all defaults)
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling:
