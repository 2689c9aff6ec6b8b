# expect: 6: key 'interactions': expected a list
time: {end: 1.0e-3, step: auto}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  materials: [glass, glass]
  restitution: 1.0
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 2.0e-3]}
