# expect: thermal.no_flow: the frozen layer (no_flow) and its stations are not implemented
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10, no_flow: {temperature: 0.3, viscosity_ratio: 1.0e4}}
