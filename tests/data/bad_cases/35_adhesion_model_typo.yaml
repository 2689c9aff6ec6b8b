# expect: 11: key 'interactions[0].adhesion.model': unknown adhesion model 'constnat' (none, constant, linear_gravity, overlap_history)
time: {end: 1.0e-3, step: auto}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [glass, glass]
    restitution: 1.0
    static_friction: 0.3
    adhesion:
      model: constnat
      fraction: 0.01
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 2.0e-3]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
