# expect: (top level): expected a mapping
- just
- a list
