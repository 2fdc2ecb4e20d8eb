# expect: YAML syntax error: unexpected
  figures: false
  
  fields: false
, [1, 0.25], [1, 1, 1], n: 41}, {from: [0, 0.5], to: [2, 0.5], n: 20}]
