# expect: 5: key 'walls': not allowed with scenario type direct_shear: the scenario makes its own
scenario:
  type: direct_shear
walls:
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, steel], restitution: 0.3, static_friction: 0.33}
