# expect: 4: key 'scenario.wall_material': no material named 'glass'
scenario:
  type: direct_shear
  wall_material: glass
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, steel], restitution: 0.3, static_friction: 0.33}
