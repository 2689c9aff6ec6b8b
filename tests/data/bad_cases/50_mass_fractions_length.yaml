# expect: 15: key 'fill[0].mass_fractions': needs one fraction per radius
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
    min: [-5.0e-3, -5.0e-3, 0]
    max: [5.0e-3, 5.0e-3, 5.0e-3]
    radii: [1.0e-3, 1.1e-3, 1.2e-3]
    mass_fractions: [0.5, 0.5]
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
