# The hourglass case of the default study (examples/study/study.yaml): the reference's Table 1
# parameters in a reduced hourglass sized for a 2-core machine (see the study file's
# `reductions`, which the report repeats). The study sets scenario.g_level, scenario.seed and the
# adhesion per run with --set; run one level alone with
#   build/release/sandglass run examples/study/hourglass.yaml --set scenario.g_level=0.38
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
    adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case}
  - materials: [alumina, glass]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
