# expect: 5: key 'scenario.mass_fractions': must sum to 1
scenario:
  type: direct_shear
  diameters: [200 um, 300 um]
  mass_fractions: [0.5, 0.6]
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, steel], restitution: 0.3, static_friction: 0.33}
