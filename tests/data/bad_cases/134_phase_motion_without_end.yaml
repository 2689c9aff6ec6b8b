# expect: 17: key 'walls[0].motion[1].end': ends on a condition, its length is not known
time: {end: 1.0e-3, step: auto}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 2.0e-3]}
walls:
  - type: plane
    material: glass
    point: [0, 0, 0]
    normal: [0, 0, 1]
    motion:
      - {type: hold, phase: settle, start: 0.1 ms, end: 0.2 ms}
      - {type: rotate, phase: settle, axis: [1, 0, 0], pivot: [0, 0, 0], angle: 180 deg}
phases:
  - name: settle
    until: {settled: {kinetic_energy_per_particle: 1e-10 J, for: 1 ms}}
