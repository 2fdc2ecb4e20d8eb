# expect: line 3, column 1: YAML syntax error: unexpected ','
# a stray list separator alone on a line (yaml-cpp 0.7 looped forever on it)
, {from: [0, 0.5], to: [2, 0.5], n: 20}]
