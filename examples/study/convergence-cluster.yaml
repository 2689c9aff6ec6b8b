# The convergence sweep (convergence.yaml) extended to k = 2 and 1.5 for a cluster: 50 points x 5
# seeds. Cost grows as k^-4 (bead count k^-3, time step k): k = 2 is ~81x and k = 1.5 ~256x a
# k = 6 run. `sandglass study examples/study/convergence-cluster.yaml --dry-run` prints the cost
# in core-hours; `mpirun -n N sandglass study ...` shares the runs between ranks, and the runs
# already made by convergence.yaml in the same output directory are reused (same keys).
kind: sweep
name: Coarse-grain convergence of the reduced hourglass (cluster)
case: hourglass.yaml
grid:
  scenario.coarse_grain: [6, 4, 3, 2, 1.5]
  scenario.g_level: [1.0, 0.063]
  interactions[0].adhesion:
    - {model: none}
    - {model: constant, fraction: 34, gravity: earth, distance: 10 nm, coarse_grain_rule: stress}
    - {model: constant, fraction: 34, gravity: earth, distance: 10 nm, coarse_grain_rule: bond}
    - {model: constant, fraction: 2.56, gravity: earth, distance: 10 nm, coarse_grain_rule: stress}
    - {model: constant, fraction: 2.56, gravity: earth, distance: 10 nm, coarse_grain_rule: bond}
seeds: 5
keys: [mass_flow_rate_g_per_s, steady_mass_flow_rate_g_per_s, discharged_fraction,
       angle_of_repose_deg, t0_s, te_s]
jam: {key: discharged_fraction, below: 0.95}
