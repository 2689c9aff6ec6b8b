# expect: 14: key 'fill[0].max': the case would hold more than 50000000 particles
time: {end: 1.0e-3, step: auto}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [glass, glass]
    restitution: 1.0
    static_friction: 0.3
fill:
  - material: glass
    radius: 1.0e-3
    min: [0, 0, 0]
    max: [1, 1, 1]
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
