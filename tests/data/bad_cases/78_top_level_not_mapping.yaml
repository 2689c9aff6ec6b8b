# expect: 2: key '(top level)': a case file is a mapping of keys
- time
- materials
