# The ISS hourglass as a scenario: 6.72 g of alumina beads (Table 1 of the reference, sizes
# scaled 4x: about 3,300 beads instead of 195,000) poured into one chamber of the hourglass wall
# (30 x 5 x 75 mm slab, 60 degree hopper, 6 mm throat: our working dimensions), settled, flipped
# by 180 degrees in 0.1 s and discharged at 1 G. Reports Eq. 2's mass flow rate, the steady
# 20-80 % rate and the angle of repose of the heap left in the lower part (docs/scenarios.md).
#   build/release/sandglass run examples/hourglass-scenario/hourglass-scenario.yaml
#   build/release/sandglass expand examples/hourglass-scenario/hourglass-scenario.yaml   # the plain case
#   ... --set scenario.g_level=0.17 --set interactions[0].adhesion.fraction=0.05
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]          # Table 1, particle-particle
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case}
  - materials: [alumina, glass]            # Table 1, particle-solid boundary (no adhesion)
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
scenario:
  type: hourglass
  g_level: 1.0
  mass: 6.72 g
  coarse_grain: 4
  seed: 1
  flip_duration: 0.1 s
time: {step: auto, rayleigh_fraction: 0.2}
output: {directory: out, interval: 0.02 s, vtk: true}
