# expect: thermal.no_flow.viscosity_ratio: required key is missing
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10, no_flow: {temperature: 0.3}}
