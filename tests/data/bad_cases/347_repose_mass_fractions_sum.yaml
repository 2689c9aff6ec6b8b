# expect: 11: key 'scenario.mass_fractions': must sum to 1 (they sum to 0.9)
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, glass], restitution: 0.3, static_friction: 0.33}
scenario:
  type: repose
  diameters: [1 mm, 2 mm]
  mass_fractions: [0.5, 0.4]
