# expect: 4: key '(syntax)': illegal map value
time: {end: 1.0e-3}
materials:
  glass: density: 2500
