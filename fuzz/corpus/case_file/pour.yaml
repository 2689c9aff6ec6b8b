# Pour: alumina beads (Table 1 of the reference paper, sizes scaled up 6x as the paper does for
# calibration) released from a loose lattice into a 20 mm square box and left to settle.
# This is the built-in default case of `sandglass run`.
time: {end: 0.25, step: auto, rayleigh_fraction: 0.2}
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
fill:
  # diameters 222, 258, 294 um x 6; mass fractions 27.4, 45.2, 27.4 %
  - material: alumina
    radii: [0.666 mm, 0.774 mm, 0.882 mm]
    mass_fractions: [0.274, 0.452, 0.274]
    min: [-9.5 mm, -9.5 mm, 1 mm]
    max: [9.5 mm, 9.5 mm, 40 mm]
    spacing: 2.0 mm
    jitter: 0.1 mm
    seed: 7
walls:
  - {type: plane, material: wall, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: wall, point: [-10 mm, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: wall, point: [10 mm, 0, 0], normal: [-1, 0, 0]}
  - {type: plane, material: wall, point: [0, -10 mm, 0], normal: [0, 1, 0]}
  - {type: plane, material: wall, point: [0, 10 mm, 0], normal: [0, -1, 0]}
domain: {min: [-12 mm, -12 mm, -2 mm], max: [12 mm, 12 mm, 60 mm]}
output:
  directory: out
  interval: 0.01 s
  particles_csv: true
  contacts_csv: false
  vtk: true
