# expect: 2: key 'frame': not allowed with scenario type direct_shear: the direct_shear scenario runs in the laboratory frame
frame: {type: centrifuge, axis: [0, 0, 1], omega: 10 rad/s}
scenario:
  type: direct_shear
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, steel], restitution: 0.3, static_friction: 0.33}
