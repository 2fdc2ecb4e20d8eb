# expect: thermal.dry_walls: must be one of
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
filling: {inlet_velocity: 1, buffer_length: 1}
thermal: {peclet: 10, dry_walls: cold}
