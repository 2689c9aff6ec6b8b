# The flip as a nuisance: Eq. 2's rate (t0 is mid-flip, so the flip's second half falls inside
# its interval) against the flip duration, cohesionless and with the smaller real-bead adhesion of
# convergence.yaml (0.55 uN held fixed in G, stress rule: it flows at both levels; the 7.3 uN
# one jams at 0.063 G), at 1 G and 0.063 G, k = 6. beta(flip) = ln R / ln(0.063) with
# R = v(0.063) / (v(1) sqrt(0.063)). 12 points x 5 seeds = 60 runs, about half a core-hour.
kind: sweep
name: Flip duration and Eq. 2 (k = 6)
case: hourglass.yaml
grid:
  scenario.flip_duration: [0.05, 0.1, 0.3]
  scenario.g_level: [1.0, 0.063]
  interactions[0].adhesion:
    - {model: none}
    - {model: constant, fraction: 2.56, gravity: earth, distance: 10 nm, coarse_grain_rule: stress}
seeds: 5
keys: [mass_flow_rate_g_per_s, steady_mass_flow_rate_g_per_s, discharged_fraction, t0_s, te_s]
jam: {key: discharged_fraction, below: 0.95}
