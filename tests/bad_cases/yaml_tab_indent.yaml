# expect: line 5 indents with a tab: YAML indents with spaces only
name: tab-indent
domain: {length: 4, height: 1}
mesh:
	nx: 8
  ny: 4
fluid: {model: newtonian, viscosity: 1}
