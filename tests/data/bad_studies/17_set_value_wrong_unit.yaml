# expect: 4: key 'set.scenario.mass': unit 'm' is of length, expected mass
case: ../../../examples/study/hourglass.yaml
set:
  scenario.mass: 1 m
