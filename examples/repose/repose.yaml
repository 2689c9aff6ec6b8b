# Angle of repose of alumina beads (Table 1 of the reference paper, sizes scaled 6x): a tube
# 20 mm across on a rough 90 mm disc, filled, then lifted at 10 mm/s; the heap is read from the
# side by the same line fit as the hourglass.
# Run: build/release/sandglass run examples/repose/repose.yaml
scenario:
  type: repose
  material: alumina
  wall_material: glass
  g_level: 1.0
  coarse_grain: 6
  seed: 1
  cylinder_diameter: 20 mm
  base_diameter: 90 mm
  mass: 12 g
  lift_speed: 10 mm/s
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
