# expect: 12: key 'insert[0].rate': unit 'g' is of mass, expected mass rate
time: {end: 1.0e-3, step: auto}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
insert:
  - material: glass
    regions: [{type: box, min: [0, 0, 0], max: [1 cm, 1 cm, 1 cm]}]
    diameters: [1 mm]
    mass: 1 g
    rate: 2 g
    interval: 1 ms
