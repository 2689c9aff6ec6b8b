# expect: 4: key 'calibration[0].tolerance': must be in (0, 1) (relative to the target)
case: ../../../examples/study/hourglass.yaml
calibration:
  - {tolerance: 1.5}
