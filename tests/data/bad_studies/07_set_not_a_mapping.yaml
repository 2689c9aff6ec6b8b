# expect: 3: key 'set': expected a mapping of --set paths to values
case: ../../../examples/study/hourglass.yaml
set: [scenario.mass, 2 g]
