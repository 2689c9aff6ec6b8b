# expect: 4: key 'calibration[0].parameter': interactions[0].adhesion.fraction: must be >= 0 (checked at -1, the low end of calibration[0].range)
case: ../../../examples/study/hourglass.yaml
calibration:
  - parameter: interactions[0].adhesion.fraction
    range: [-1, 30]
    log: false
