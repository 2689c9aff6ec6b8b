# expect: 14: key 'phases[1].name': phase name 'settle' used twice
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
phases:
  - {name: settle, duration: 0.2 ms}
  - {name: settle, duration: 0.5 ms}
