# Insert: a random packing of alumina beads (Table 1 of the reference paper: the Gaussian fit,
# mean 258 um and std 36 um, as three sizes; coarse-grained 6x) placed without overlaps in a
# 20 mm square box at t = 0, then 1 g more poured onto it from above at 20 g/s.
# Run: sandglass run examples/insert/insert.yaml   (about a minute on 2 cores)
time: {end: 0.15, step: auto, rayleigh_fraction: 0.2}
gravity: [0, 0, -9.80665]
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  wall: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case}
  - materials: [alumina, wall]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: none}
insert:
  - material: alumina
    regions:
      - {type: box, min: [-10 mm, -10 mm, 0], max: [10 mm, 10 mm, 15 mm]}
    distribution: {type: gaussian, mean: 258 um, std: 36 um}
    coarse_grain: 6
    mass: 3 g
    seed: 1
  - material: alumina
    regions:
      - {type: cylinder, base: [0, 0, 20 mm], axis: [0, 0, 1], radius: 6 mm, height: 10 mm}
    distribution: {type: gaussian, mean: 258 um, std: 36 um}
    coarse_grain: 6
    mass: 1 g
    seed: 2
    velocity: [0, 0, -0.2]
    rate: 20 g/s
    interval: 10 ms
    start: 0
walls:
  - {type: plane, material: wall, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: wall, point: [-10 mm, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: wall, point: [10 mm, 0, 0], normal: [-1, 0, 0]}
  - {type: plane, material: wall, point: [0, -10 mm, 0], normal: [0, 1, 0]}
  - {type: plane, material: wall, point: [0, 10 mm, 0], normal: [0, -1, 0]}
domain: {min: [-12 mm, -12 mm, -2 mm], max: [12 mm, 12 mm, 40 mm]}
output:
  directory: out
  interval: 0.01 s
  particles_csv: true
  contacts_csv: false
  vtk: true
