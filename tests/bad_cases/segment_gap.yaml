# expect: boundaries.bottom[1].from: must equal the previous segment's end 1
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
boundaries:
  bottom: [{to: 1, type: no_slip}, {from: 1.5, type: traction_free}]
