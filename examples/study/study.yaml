# The default study: the reference's Section 4 at its six gravity levels, on a reduced hourglass
# that runs on 2 cores in about 10 minutes (`sandglass study` with no file runs this one).
#   build/release/sandglass study examples/study/study.yaml --out out/study
# Format: docs/study.md. Every number the report prints is in out/study/study.json.
name: Gravity dependency of adhesion, reduced hourglass (default study)
case: hourglass.yaml
levels: [0.063, 0.17, 0.38, 0.50, 0.75, 1.0]
targets:
  law: {alpha: 15.41, beta: 0.0836}   # Eq. 3 of the reference, g/s
  scale: 1.0
calibration:
  - parameter: interactions[0].adhesion.fraction
    range: [0.015, 30.0]
    match: mass_flow_rate_g_per_s
    tolerance: 0.05
    max_runs: 6
    replicates: 1
force: {density: 3827 kg/m^3, diameter: 222 um}
validation: true
centrifuge: {level: 0.38, radius: 0.5 m}
reductions:
  - "Coarse grain k = 6 (bead diameters 1332 / 1548 / 1764 um): 965 beads per run instead of about 195,000; the full 6.72 g."
  - "Hourglass throat 8 mm (5.2 mean bead diameters) and slab 6.5 mm thick (4.2 diameters) instead of the assumed 6 mm and 5 mm, so that the coarse beads do not jam; chamber 30 mm wide, 75 mm long, 60 degree hopper as assumed. The flight hourglass's dimensions are not published: every dimension is an assumption."
  - "Targets: the experiment's law unscaled (targets.scale 1). Beverloo's law would put the wider throat and slab about 1.3x above the assumed flight geometry, which is itself unknown; the calibrated f_adh is therefore conditional on this geometry, while the trend with G is what the calibration measures."
  - "One seed per run; the rate scatters by about 5-10 % between seeds (partial jams at 5 bead diameters), comparable with the 5 % tolerance; at most 6 runs per level, then the interpolated root is confirmed by one run."
  - "Flip of 0.1 s (smootherstep) at every level; the flight hourglass's flip speed is not published."
