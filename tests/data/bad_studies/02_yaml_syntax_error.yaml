# expect: 4: key '(yaml)': end of sequence flow not found
case: ../../../examples/study/hourglass.yaml
levels: [0.17, 1.0
