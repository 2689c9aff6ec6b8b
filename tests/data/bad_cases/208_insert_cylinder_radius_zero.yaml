# expect: 10: key 'insert[0].regions[0].radius': must be > 0
time: {end: 1.0e-3, step: auto}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
insert:
  - material: glass
    regions:
      - {type: cylinder, base: [0, 0, 0], radius: 0, height: 1 cm}
    diameters: [1 mm]
    count: 10
