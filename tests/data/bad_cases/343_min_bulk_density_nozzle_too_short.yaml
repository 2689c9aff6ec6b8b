# expect: 13: key 'scenario.nozzle_length': must exceed mould_height + overfill
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, glass], restitution: 0.3, static_friction: 0.33}
scenario:
  type: min_bulk_density
  coarse_grain: 6
  mould_diameter: 30 mm
  mould_height: 20 mm
  nozzle_length: 20 mm
