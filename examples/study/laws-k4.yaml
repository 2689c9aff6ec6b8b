# The laws study of laws.yaml at coarse grain k = 4 (3256 beads instead of 965): the check that its
# ranking and fitted values hold as k shrinks (docs/convergence.md: the cohesionless response is
# converged at k = 6, the cohesive one grows as k shrinks; at 0.55 uN the rate at 0.063 G falls
# by 9 % at k = 6, 14 % at k = 4, 17 % at k = 3). The same laws and targets, grids moved down
# where k = 6 jammed or fitted at the grid's end. 17 values x 6 levels x 4 seeds = 408 runs at
# 53 s (1 G) and 76 s (0.38 G) on an idle core to 135-276 s (0.063 G, with builds beside them)
# each (docs/data/laws-k4; 3.3 times the same runs at k = 6): about 13 to 15 core-hours (4 seeds
# as laws.yaml: at 2 the ranking at k = 6 turned on how the errors were estimated, docs/laws.md). laws-k4-check.yaml is
# the part of it that fits one session. It resumes where it stopped: run it in the background
# over several sessions and keep the finished runs (scripts/keep-runs.sh out/laws-k4
# docs/data/laws-k4).
#   build/release/sandglass study examples/study/laws-k4.yaml --out out/laws-k4 --workers 2
name: Adhesion laws across the gravity levels, reduced hourglass (k = 4, stress rule)
set: {scenario.coarse_grain: 4}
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
    values: [2, 5, 10, 20]
    seeds: 4
  # a force independent of G (van der Waals; Takase et al. 2025): F = f g0 m, 0.2 to 0.8 uN (at
  # k = 6 the hourglass jams at 0.063 G by f = 5, 1.1 uN: docs/convergence.md)
  - name: constant, g0 (G-independent)
    adhesion: {model: constant, gravity: earth, distance: 10 nm, coarse_grain_rule: stress}
    parameter: fraction
    values: [0.5, 1, 1.8, 2.56, 3.6]
    seeds: 4
  # Eq. 4's form with the reference's slope: F = 7.31 uN G + b on the real pair
  - name: linear_gravity, a = 7.31 uN
    adhesion: {model: linear_gravity, a: 7.31e-6, reference_mass: 2.1924e-8, distance: 10 nm,
               coarse_grain_rule: stress}
    parameter: b
    values: [0.09e-6, 0.2e-6, 0.35e-6, 0.5e-6]
    seeds: 4
  # memory: Table 1's static f = 0.015 plus kappa E* R* delta_max (p = 1)
  - name: overlap_history, f = 0.015
    adhesion: {model: overlap_history, fraction: 0.015, gravity: case, distance: 10 nm,
               coarse_grain_rule: stress}
    parameter: coefficient
    values: [0.0005, 0.001, 0.002, 0.003]
    seeds: 4
# each fitted law, unchanged, on the static tests (the reference: 2.116 g/cm3; the direct shear's
# residual friction angle of Table 1's calibration); `set:` is the hourglass's, not theirs
static:
  - name: minimum bulk density
    case: ../min_bulk_density/min_bulk_density.yaml
    key: bulk_density_g_per_cm3
    reference: 2.116
  - name: direct shear, residual friction angle
    case: ../direct_shear/direct_shear.yaml
    key: residual_friction_angle_deg
reductions:
  - "Coarse grain k = 4 (3256 beads), the stress rule for every adhesion (the real beads' force times k^2); the default study's vessel (8 mm throat, 6.5 mm slab). docs/convergence.md: at k = 4 the cohesive response is still not converged (it grows from k = 6 to 4 to 3)."
  - "One free parameter per law on a grid of 4 or 5 values, 4 seeds a point; the fitted value minimises chi^2 on the response surface through the values that flowed."
  - "The static tests are the examples' own cases (the direct shear at k = 6, as the reference calibrated it), not run at k = 4."
