# expect: 10: key 'walls': not allowed with scenario type min_bulk_density: the scenario builds its own walls
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, glass], restitution: 0.3, static_friction: 0.33}
scenario: {type: min_bulk_density, coarse_grain: 6}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
