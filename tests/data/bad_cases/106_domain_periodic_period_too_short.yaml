# expect: 16: key 'domain.periodic': the period along y (0.007 m) is shorter than 3 neighbour cells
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
domain:
  min: [-10 mm, -2 mm, -10 mm]
  max: [10 mm, 5 mm, 10 mm]
  periodic: [x, y]
