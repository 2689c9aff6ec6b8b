# expect: 5: key 'set.scenario.mass': key given twice
case: ../../../examples/study/hourglass.yaml
set:
  scenario.mass: 2 g
  scenario.mass: 3 g
