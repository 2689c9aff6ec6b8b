# The `paper` preset: the reference's Section 4 at full size, for a machine with many cores or a
# cluster (`mpirun -n N sandglass study examples/study/paper.yaml --out out/paper`). Real bead
# sizes (222/258/294 um, coarse grain 1), the full 6.72 g (about 2e5 beads), the hourglass
# wall's default dimensions (assumed: the flight hourglass's are not published), two seeds at an
# accepted value. Size it first with --dry-run (particle counts and a timed cost estimate).
name: Gravity dependency of adhesion, full size (paper preset)
case: hourglass.yaml
set:
  scenario.coarse_grain: 1
  scenario.mass: 6.72 g
  scenario.throat_width: 6 mm    # the wall's default (the default study widens it for k = 6)
  scenario.thickness: 5 mm
levels: [0.063, 0.17, 0.38, 0.50, 0.75, 1.0]
targets:
  law: {alpha: 15.41, beta: 0.0836}
calibration:
  # at full size the paper's a, b mean f_adh of about 34 to 41 (issue 8): the range reaches 100
  - parameter: interactions[0].adhesion.fraction
    range: [0.015, 100]
    match: mass_flow_rate_g_per_s
    tolerance: 0.03
    max_runs: 10
    replicates: 2
    max_seeds: 3
force: {density: 3827 kg/m^3, diameter: 222 um}
validation: true
centrifuge: {level: 0.38, radius: 0.5 m}
reductions:
  - "none in size: real bead diameters and the full 6.72 g; the hourglass dimensions are the wall's defaults (assumed, not published)"
