# Minimum bulk density by the funnel method of JIS A 1224 with alumina beads (Table 1 of the
# reference paper, sizes scaled 6x as the paper did for its calibration and this test).
# Reduced to run in minutes on 2 cores: the mould is 0.4 of the standard's size in every direction
# (24 mm across, 16 mm deep instead of 60 x 40 mm: 15 mean bead diameters across at 6x) and the
# nozzle 26 mm long instead of 70 mm; the nozzle keeps the standard's 12 mm bore (7.7 mean bead
# diameters at 6x).
# Run: build/release/sandglass run examples/min_bulk_density/min_bulk_density.yaml
scenario:
  type: min_bulk_density
  material: alumina
  wall_material: glass
  g_level: 1.0
  coarse_grain: 6
  seed: 1
  mould_diameter: 24 mm
  mould_height: 16 mm
  nozzle_diameter: 12 mm
  nozzle_length: 26 mm
time: {step: auto, rayleigh_fraction: 0.2}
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
    adhesion: {model: none}
output: {directory: out}
