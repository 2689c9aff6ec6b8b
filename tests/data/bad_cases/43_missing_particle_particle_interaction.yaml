# expect: 8: key 'interactions': no interaction for particle materials [glass, steel]
time: {end: 1.0e-3, step: auto}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
  steel: {density: 7800, youngs_modulus: 2.0e8, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0}
  - {materials: [steel, steel], restitution: 1.0}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 2.0e-3]}
  - {material: steel, radius: 1.0e-3, position: [0, 0, 5.0e-3]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
