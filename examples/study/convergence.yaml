# Coarse-grain convergence of the reduced hourglass (issue: "the study's answer must hold").
# One fixed vessel (the default study's: 8 mm throat, 6.5 mm slab, examples/study/hourglass.yaml),
# the beads coarse-grained k = 6, 4, 3 times, at 1 G and 0.063 G, without adhesion and with two
# G-independent real-bead adhesions under each coarse-graining rule:
#   f = 34 with gravity: earth is F = 34 g0 m(222 um) = 7.3 uN on two of the smallest real beads,
#   the reference's F(1 G) = 7.31 + 0.09 uN (Eq. 4); f = 2.56 is 0.55 uN, its F(0.063 G) (a force
#   fixed in G at 7.3 uN is 16 times the weight's share at 0.063 G and jams the hourglass there:
#   measured, all seeds at k = 6). The stress rule gives the coarse pair k^2 F (f / k per coarse
#   bead), the bond rule k^3 F (f itself).
# 30 points x 5 seeds = 150 runs. `sandglass study examples/study/convergence.yaml --dry-run`
# bounds the cost by each run's discharge_max: 52 core-hours; the runs end when the upper part is
# empty (or jammed), and measured single runs (1 G: 11 s at k = 6, 40 s at k = 4) put it near
# 8 core-hours, k = 3 at 0.063 G most of it. The study resumes where it stopped: run it in the background and
# let it finish over several sessions (the grid's first axis is k, so k = 6 finishes first).
# The cluster preset (convergence-cluster.yaml) adds k = 2 and 1.5. Write-up: docs/convergence.md.
kind: sweep
name: Coarse-grain convergence of the reduced hourglass
case: hourglass.yaml
grid:
  scenario.coarse_grain: [6, 4, 3]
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
reductions:
  - "the vessel is the default study's reduced hourglass (8 mm throat, 6.5 mm slab, 6.72 g): the
    flight hourglass's dimensions are not published"
  - "the adhesion is the reference's magnitude at 1 G held fixed in G (gravity: earth), one value"
