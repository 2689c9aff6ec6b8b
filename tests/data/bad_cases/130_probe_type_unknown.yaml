# expect: 14: key 'probes[1].type': unknown probe type 'massflow'
time: {end: 1.0e-3, step: auto}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 2.0e-3]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
probes:
  - {name: lid, type: wall_force, wall: 0}
  - {name: flow, type: massflow, region: {type: box, min: [0, 0, 0], max: [1, 1, 1]}}
