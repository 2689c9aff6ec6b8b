# A cheaper check of laws-k4.yaml: does the ranking of the k = 6 laws study (docs/laws.md) hold at
# k = 4? The full k = 4 study is about 13 to 15 core-hours, more than one session has. This one
# keeps the same targets and a subset of the same values and levels: three levels spread in ln G
# (0.063, 0.38, 1) and three values of each grid, 4 seeds a point. Its runs are the full study's
# own runs (a run's key is its case text), so nothing it runs is lost to the full study: keep them
# in docs/data/laws-k4 with scripts/keep-runs.sh (with results.csv: the runs directory holds the
# k = 6 study's too, for the static runs). With 2 ratios and one parameter each law has 1 degree
# of freedom: a check of the order, not the deliverable. The three laws ranked first at k = 6 are
# in; overlap_history, last there by delta AIC 140, is left out to fit one session. 108 law runs,
# about 3 core-hours: 135 to 276 s each at 0.063 G (with builds beside them), 76 s at 0.38 G and
# 53 s at 1 G on an idle core.
#   mkdir -p out/laws-k4-check && cp -r docs/data/laws-k4/runs docs/data/laws/runs out/laws-k4-check/
#   build/release/sandglass study examples/study/laws-k4-check.yaml --out out/laws-k4-check --workers 2
name: Adhesion laws across the gravity levels, reduced hourglass (k = 4, stress rule), three levels
set: {scenario.coarse_grain: 4}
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
  - name: constant, local g (Eq. 1)
    adhesion: {model: constant, gravity: case, distance: 10 nm, coarse_grain_rule: stress}
    parameter: fraction
    values: [5, 10, 20]
    seeds: 4
  - name: linear_gravity, a = 7.31 uN
    adhesion: {model: linear_gravity, a: 7.31e-6, reference_mass: 2.1924e-8, distance: 10 nm,
               coarse_grain_rule: stress}
    parameter: b
    values: [0.2e-6, 0.35e-6, 0.5e-6]
    seeds: 4
  - name: constant, g0 (G-independent)
    adhesion: {model: constant, gravity: earth, distance: 10 nm, coarse_grain_rule: stress}
    parameter: fraction
    values: [1.8, 2.56, 3.6]
    seeds: 4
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
  - "Three levels of six (0.063, 0.38, 1 G) and 3 values of the grids of the three laws ranked first at k = 6 (overlap_history, last there, left out), 4 seeds a point: 1 degree of freedom per law, a check of the k = 6 order."
  - "The static tests are the examples' own cases (the direct shear at k = 6, as the reference calibrated it), not run at k = 4."
