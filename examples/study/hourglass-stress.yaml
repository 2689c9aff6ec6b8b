# The default study's reduced hourglass (examples/study/hourglass.yaml) with the reference's 1 G
# adhesion, F = 7.4 uN on two 222 um beads (f = 34 with gravity: case), stated for the real beads
# and scaled to the coarse ones by the stress rule (adhesion.coarse_grain_rule: stress, F ~ k^2).
# The case of examples/study/ratio.yaml; run one level alone with
#   build/release/sandglass run examples/study/hourglass-stress.yaml --set scenario.g_level=0.38
scenario:
  type: hourglass
  g_level: 1.0
  mass: 6.72 g
  coarse_grain: 6
  throat_width: 8 mm       # 5.2 bead diameters at k = 6 (the assumed flight hourglass: 6 mm)
  thickness: 6.5 mm        # 4.2 bead diameters (assumed: 5 mm)
  seed: 1
  flip_duration: 0.1 s
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 34, distance: 10 nm, gravity: case, coarse_grain_rule: stress}
  - materials: [alumina, glass]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
