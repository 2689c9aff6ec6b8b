# expect: 3: key 'levels': every level must be > 0 (in G)
case: ../../../examples/study/hourglass.yaml
levels: [0.17, 0]
