# expect: 11: key 'insert[0].mass': no room
time: {end: 1.0e-3, step: auto}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
insert:
  - material: glass
    regions: [{type: box, min: [0, 0, 0], max: [5 mm, 5 mm, 5 mm]}]
    diameters: [1 mm]
    mass: 1 g
