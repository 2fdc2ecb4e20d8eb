# expect: filling.buffer_length: must be in (0, domain.length) = (0, 4), got 4
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling: {buffer_length: 4}
