# expect: 10: key 'scenario.mould_height': is of mass, expected length
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, glass], restitution: 0.3, static_friction: 0.33}
scenario:
  type: min_bulk_density
  mould_height: 16 g
