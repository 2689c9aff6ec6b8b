# Hourglass flip: the quasi-two-dimensional ISS hourglass (our working dimensions: a 30 mm wide,
# 5 mm thick, 75 mm long slab, 60 degree hopper apex angle, 6 mm throat) with alumina beads
# (Table 1 of the reference; sizes scaled 3x) settled in the lower chamber, flipped by 180 degrees
# about the slab normal in 0.5 s, then left to drain through the throat at 1 G.
# Run: build/release/sandglass run examples/hourglass/hourglass.yaml   (a few minutes on 2 cores)
time: {end: 1.65, step: auto, rayleigh_fraction: 0.2}
gravity: [0, 0, -9.80665]
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case}
  - materials: [alumina, glass]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
fill:
  # diameters 222, 258, 294 um x 3; mass fractions 27.4, 45.2, 27.4 % (Figure 1 of the reference)
  - material: alumina
    radii: [0.333 mm, 0.387 mm, 0.441 mm]
    mass_fractions: [0.274, 0.452, 0.274]
    min: [-14.5 mm, -2.4 mm, -37.3 mm]
    max: [14.5 mm, 2.4 mm, -21.0 mm]
    spacing: 0.95 mm
    jitter: 0.03 mm
    seed: 11
walls:
  - type: hourglass
    material: glass
    chamber_width: 30 mm
    thickness: 5 mm
    total_length: 75 mm
    hopper_half_angle: 30 deg
    throat_width: 6 mm
    throat_length: 2 mm
    motion:
      - {type: rotate, start: 0.15 s, end: 0.65 s, axis: [0, 1, 0], pivot: [0, 0, 0], angle: 180 deg, profile: smootherstep}
domain: {min: [-60 mm, -60 mm, -60 mm], max: [60 mm, 60 mm, 60 mm]}
output:
  directory: out
  interval: 0.01 s
  particles_csv: true
  contacts_csv: false
  vtk: true
checkpoint: {interval: 0.25 s}
