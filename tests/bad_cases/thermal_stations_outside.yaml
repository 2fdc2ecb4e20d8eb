# expect: thermal.stations[1]: x = 5 is outside the domain [0, 4]
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
thermal: {peclet: 10, stations: [2, 5]}
