# The default study: the reference's Section 4 at its six gravity levels, on a reduced hourglass
# that runs on 2 cores in about 15 minutes (`sandglass study` with no file runs this one).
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
  - "to be measured"
