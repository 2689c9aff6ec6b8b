# The default study: the reference's Section 4 at its six gravity levels, on a reduced hourglass
# that runs on 2 cores in about 7 minutes (`sandglass study` with no file runs this one).
#   build/release/sandglass study examples/study/study.yaml --out out/study
# Format: docs/study.md. Every number the report prints is in out/study/study.json.
# Chosen from the coarse-grain convergence study (docs/convergence.md):
# - the adhesion is stated for the real beads and scaled to the coarse ones by the stress rule
#   (F ~ k^2): with the bond rule (F ~ k^3, keeping f_adh) the coarse hourglass jams where the
#   real one flows; under the stress rule the cohesionless and cohesive responses of k = 6 and
#   k = 4 are closest (the cohesionless ones agree to 1 standard error after Beverloo);
# - ratio targets (targets.mode: ratio): the flight hourglass's size is not published, and a
#   coarse model of any vessel is off by Beverloo's bias; both cancel in v(G) / v(1 G);
# - the anchor: 1 G keeps the reference's 1 G adhesion, F = 7.4 uN on two 222 um beads (Eq. 4 at
#   G = 1, 34 times their weight: f = 34 with gravity: case), not calibrated; each other level's
#   real-bead f is calibrated so that its Eq. 2 rate is the anchor's times G^(0.0836 + 0.5);
# - two sweep seeds (the anchor's rate and its standard error); a jammed run tells the
#   calibration it went too far.
name: Gravity dependency of adhesion, reduced hourglass (default study)
case: hourglass.yaml
set:
  interactions[0].adhesion: {model: constant, fraction: 34, distance: 10 nm, gravity: case,
                             coarse_grain_rule: stress}
levels: [0.063, 0.17, 0.38, 0.50, 0.75, 1.0]
sweep: {seeds: 2}
targets:
  mode: ratio
  law: {alpha: 15.41, beta: 0.0836}   # Eq. 3 of the reference: its shape, v(G) / v(1 G)
calibration:
  - parameter: interactions[0].adhesion.fraction
    range: [5, 150]
    match: mass_flow_rate_g_per_s
    tolerance: 0.05
    max_runs: 5
    replicates: 1
force: {density: 3827 kg/m^3, diameter: 222 um}
# the report's "Against the coarse-grain convergence study": this study's k against k -> 1
convergence: ../../docs/data/convergence/convergence.json
validation: true
centrifuge: false
reductions:
  - "Coarse grain k = 6 (bead diameters 1332 / 1548 / 1764 um): 965 beads per run instead of about 195,000; the full 6.72 g. The adhesion is stated for the real beads (f, F = f G g0 m(222 um)) and scaled to the coarse ones by the stress rule (F ~ k^2: f / 6 per coarse bead)."
  - "Hourglass throat 8 mm (5.2 mean bead diameters) and slab 6.5 mm thick (4.2 diameters) instead of the assumed 6 mm and 5 mm, so that the coarse beads do not jam; chamber 30 mm wide, 75 mm long, 60 degree hopper as assumed. The flight hourglass's dimensions are not published; ratio targets cancel the vessel's size to first order."
  - "The 1 G level keeps the reference's 1 G adhesion (f = 34, 7.3 uN on two 222 um beads): the anchor of the ratios, not calibrated."
  - "Two seeds in the sweep; one seed per calibration run (at most 5 per level); validation with the fitted law once per level."
  - "Flip of 0.1 s (smootherstep) at every level; the flight hourglass's flip speed is not published. Eq. 2's interval starts mid-flip: at k = 6 a 0.05 / 0.1 / 0.3 s flip gives the cohesionless beta -0.041 / -0.037 / -0.019 (docs/convergence.md)."
