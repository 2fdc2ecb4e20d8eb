# expect: thermal.no_flow.temperature: must be in (0.02, 0.98)
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10, no_flow: {temperature: 1.2, viscosity_ratio: 1.0e4}}
