# expect: 4: key 'calibration[0].parameter': interactions[0].adhesion.fractoin: unknown key (allowed here: model, fraction, distance
case: ../../../examples/study/hourglass.yaml
calibration:
  - parameter: interactions[0].adhesion.fractoin
    range: [0.015, 30]
