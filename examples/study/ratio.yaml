# A candidate for the default study, chosen from the convergence study (docs/convergence.md):
# the gravity trend calibrated with ratio targets, the reference's 1 G adhesion kept as the anchor.
#   build/release/sandglass study examples/study/ratio.yaml --out out/ratio
# - ratio targets (targets.mode: ratio): the flight hourglass's size is not published and a
#   coarse-grained model of any vessel is off by Beverloo's bias; both cancel in v(G) / v(1 G);
# - the anchor: 1 G keeps the reference's 1 G adhesion, F = 7.4 uN on two 222 um beads
#   (Eq. 4 at G = 1: 34 times their weight, f = 34 with gravity: case), stated for the real beads
#   and scaled to the coarse ones by the stress rule (k^2 F: f / k = 5.7 at k = 6), under which
#   the convergence study's responses of k = 6 and k = 4 are closest;
# - each other level's real-bead f is calibrated so that its Eq. 2 rate is the anchor's times
#   G^(0.0836 + 0.5) (Eq. 3's shape); a jammed run tells the calibration it went too far.
name: Gravity dependency of adhesion, ratio targets (candidate default)
case: hourglass-stress.yaml
levels: [0.063, 0.17, 0.38, 0.50, 0.75, 1.0]
sweep: {seeds: 2}
targets:
  mode: ratio
  law: {alpha: 15.41, beta: 0.0836}
calibration:
  - parameter: interactions[0].adhesion.fraction
    range: [5, 150]
    match: mass_flow_rate_g_per_s
    tolerance: 0.05
    max_runs: 5
    replicates: 1
force: {density: 3827 kg/m^3, diameter: 222 um}
validation: true
centrifuge: false
reductions:
  - "Coarse grain k = 6 (bead diameters 1332 / 1548 / 1764 um): 965 beads per run; the full 6.72 g. The adhesion is stated for the real beads and scaled by the stress rule (F ~ k^2)."
  - "Hourglass throat 8 mm and slab 6.5 mm (the default study's vessel); ratio targets cancel its size."
  - "The 1 G level keeps the reference's 1 G adhesion (f = 34, 7.4 uN): the anchor of the ratios, not calibrated."
  - "Two seeds in the sweep (the anchor's rate and its standard error); one seed per calibration run."
  - "Flip of 0.1 s: Eq. 2's interval starts mid-flip, which at k = 6 moves beta by about -0.04 (docs/convergence.md, flip)."
