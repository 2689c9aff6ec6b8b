# expect: 10: key 'insert[0].distribution.std': must be below the mean
time: {end: 1.0e-3, step: auto}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
insert:
  - material: glass
    regions: [{type: box, min: [0, 0, 0], max: [1 cm, 1 cm, 1 cm]}]
    distribution: {type: gaussian, mean: 258 um, std: 300 um}
    count: 10
