# Direct shear of alumina beads with the reference's Table 1 parameters, coarse-grained 6x as in
# its calibration (Section 2.2): a dense and a loose packing, each sheared at three normal
# stresses; peak and residual strength per run, Mohr-Coulomb lines over the stresses.
# Run: build/release/sandglass run examples/direct_shear/direct_shear.yaml
# Reduced to run in a few minutes on 2 cores (see docs/examples.md): a 16 x 8 mean-diameter box
# (the scenario's default is 30 x 20), a 10-diameter specimen (default 16), ~1,570 beads.
scenario:
  type: direct_shear
  packing: [dense, loose]
  normal_stress: [2.5 kPa, 5 kPa, 7.5 kPa]
  coarse_grain: 6            # diameters 222, 258, 294 um x 6 (the scenario's default sizes)
  seed: 1
  g_level: 1.0
  box_length: 24.8 mm        # 16 mean diameters (1.548 mm)
  box_width: 12.4 mm         # 8
  height: 15.5 mm            # 10: the shear plane at half of it
  shear_displacement: 7.4 mm # 30 % of the box length, for the dense packing's residual
  inertial_number: 2.0e-3    # sets the shear speed at the smallest stress
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case}
  - materials: [alumina, steel]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
guards: {max_overlap_fraction: 0.25}   # the shear runs' default (docs/direct-shear.md)
output:
  directory: out
  vtk: true
