# Candidate adhesion laws, each fitted to all six gravity levels at once (docs/study.md: `laws:`;
# issue: one adhesion law for static and dynamic behaviour). The default study's reduced
# hourglass (k = 6, stress rule; hourglass.yaml) and ratio targets: a law's rate ratio
# v(G) / v(1 G), at the same parameter value at every level, against the experiment's
# G^(0.0836 + 0.5). Every adhesion is stated for the real beads (222 um pair) and scaled to the
# coarse ones by the stress rule. No per-level calibration: each law has one free parameter on a
# grid of 4 or 5 values, 4 seeds a point: 4 x 6 x 4 = 96 runs a law (120 with 5 values), about
# 30 to 40 core-minutes at k = 6 on an idle core (2 seeds gave a ranking that turned on how the
# seeds' scatter was estimated: docs/laws.md); the 10 static runs add about 25 core-minutes
# (the direct shear runs whole, 2 preparations and 6 shears, in about 100 s; the minimum bulk
# density takes 2 to 3 min).
#   build/release/sandglass study examples/study/laws.yaml --out out/laws --workers 2
name: Adhesion laws across the gravity levels, reduced hourglass (k = 6, stress rule)
case: hourglass.yaml
levels: [0.063, 0.17, 0.38, 0.50, 0.75, 1.0]
sweep: {seeds: 2}
targets:
  mode: ratio
  law: {alpha: 15.41, beta: 0.0836}
calibration: []
validation: false
centrifuge: false
laws:
  # the reference's form, one f for every level: F = f G g0 m (Eq. 1 with the local g). Every
  # force of the model then scales with G but the stiffness: the flow is self-similar, and the
  # ratio hardly depends on f
  - name: constant, local g (Eq. 1)
    adhesion: {model: constant, gravity: case, distance: 10 nm, coarse_grain_rule: stress}
    parameter: fraction
    values: [10, 20, 34, 60]
    seeds: 4
  # a force independent of G (van der Waals; Takase et al. 2025): F = f g0 m, 0.2 to 0.8 uN (at
  # k = 6 the hourglass jams at 0.063 G by f = 5, 1.1 uN: docs/convergence.md)
  - name: constant, g0 (G-independent)
    adhesion: {model: constant, gravity: earth, distance: 10 nm, coarse_grain_rule: stress}
    parameter: fraction
    values: [1, 1.8, 2.56, 3.6]
    seeds: 4
  # Eq. 4's form with the reference's slope: F = 7.31 uN G + b on the real pair
  - name: linear_gravity, a = 7.31 uN
    adhesion: {model: linear_gravity, a: 7.31e-6, reference_mass: 2.1924e-8, distance: 10 nm,
               coarse_grain_rule: stress}
    parameter: b
    values: [0.09e-6, 0.3e-6, 0.5e-6, 0.75e-6]
    seeds: 4
  # memory: Table 1's static f = 0.015 plus kappa E* R* delta_max (p = 1)
  - name: overlap_history, f = 0.015
    adhesion: {model: overlap_history, fraction: 0.015, gravity: case, distance: 10 nm,
               coarse_grain_rule: stress}
    parameter: coefficient
    values: [0.001, 0.002, 0.003, 0.004, 0.007]
    seeds: 4
# each fitted law, unchanged, on the static tests (the reference: 2.116 g/cm3; the direct shear's
# residual friction angle of Table 1's calibration)
static:
  - name: minimum bulk density
    case: ../min_bulk_density/min_bulk_density.yaml
    key: bulk_density_g_per_cm3
    reference: 2.116
  - name: direct shear, residual friction angle
    case: ../direct_shear/direct_shear.yaml
    key: residual_friction_angle_deg
reductions:
  - "Coarse grain k = 6 (965 beads), the stress rule for every adhesion (the real beads' force times k^2); the default study's vessel (8 mm throat, 6.5 mm slab). docs/convergence.md: the cohesionless response is converged at k = 6, the cohesive one is not (it grows as k shrinks)."
  - "One free parameter per law on a grid of 4 or 5 values, 4 seeds a point; the fitted value minimises chi^2 on the response surface through the values that flowed."
