# expect: 7: key 'laws[0].adhesion': interactions[0].adhesion.coefficient: must be >= 0
case: ../../../examples/study/hourglass.yaml
calibration: []
centrifuge: false
laws:
  - name: memory
    adhesion: {model: overlap_history, fraction: 0.015}
    parameter: coefficient
    values: [-0.01, 0.01, 0.1]
