# expect: 4: key 'set.scenario.mass=2': expected a --set path like a.b[0].c
case: ../../../examples/study/hourglass.yaml
set:
  "scenario.mass=2": 1
