# expect: 10: key '(file)': a case file is one YAML document; this one holds 2
# a stream of two cases (as `sandglass expand` prints a multi-run scenario's sub-runs): refused,
# never run as its first document alone
time: {end: 1.0e-3}
materials:
  glass: {density: 2500 kg/m^3, youngs_modulus: 1 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5}
particles: [{material: glass, radius: 1 mm, position: [0, 0, 0]}]
---
time: {end: 1.0e-3}
