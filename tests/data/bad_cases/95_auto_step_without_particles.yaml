# expect: 4: key 'time.step': 'auto' needs at least one particle
time:
  end: 1.0e-3
  step: auto
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [glass, glass]
    restitution: 1.0
    static_friction: 0.3
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
