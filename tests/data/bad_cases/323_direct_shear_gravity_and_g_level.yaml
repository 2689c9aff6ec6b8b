# expect: 5: key 'scenario.g_level': given together with gravity (line 2)
gravity: [0, 0, -1.62]
scenario:
  type: direct_shear
  g_level: 0.5
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, steel], restitution: 0.3, static_friction: 0.33}
