# expect: 17: key 'domain.periodic': a rotating frame is not periodic
time: {end: 1.0e-3, step: auto}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [glass, glass]
    restitution: 1.0
    static_friction: 0.3
particles:
  - {material: glass, radius: 1 mm, position: [0, 0, 5 mm]}
  - {material: glass, radius: 1 mm, position: [5 mm, 0, 5 mm]}
frame: {type: centrifuge, axis: [0, 0, 1], omega: 10 rad/s}
domain:
  min: [-1, -1, -1]
  max: [1, 1, 1]
  periodic: [x]
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
