# expect: line 6: a second YAML document starts here; a case file holds one document
name: two
domain: {length: 4, height: 1}
mesh: {nx: 8, ny: 4}
fluid: {model: newtonian, viscosity: 1}
---
name: other
mesh: {nx: 80, ny: 40}
