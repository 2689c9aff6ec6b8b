# laws.yaml (k = 6) on the three levels of laws-k4-check.yaml (0.063, 0.38, 1 G), without the
# static tests: the like-for-like k = 6 side of that check. Every run is one of laws.yaml's, kept
# in docs/data/laws, so it reruns nothing (a few seconds):
#   mkdir -p out/laws-k6-3levels && cp -r docs/data/laws/runs out/laws-k6-3levels/
#   build/release/sandglass study examples/study/laws-k6-3levels.yaml --out out/laws-k6-3levels
name: Adhesion laws across the gravity levels, reduced hourglass (k = 6, stress rule), three levels
case: hourglass.yaml
levels: [0.063, 0.38, 1.0]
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
reductions:
  - "Coarse grain k = 6 (965 beads), the stress rule for every adhesion (the real beads' force times k^2); the default study's vessel (8 mm throat, 6.5 mm slab). docs/convergence.md: the cohesionless response is converged at k = 6, the cohesive one is not (it grows as k shrinks)."
  - "One free parameter per law on a grid of 4 or 5 values, 4 seeds a point; the fitted value minimises chi^2 on the response surface through the values that flowed."
  - "Three levels of six (0.063, 0.38, 1 G), as laws-k4-check.yaml: 1 degree of freedom per law. No static tests (laws.yaml has them)."
