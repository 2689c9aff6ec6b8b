# expect: 4: key 'set.scenario.mass': the value is not YAML: end of sequence flow not found
case: ../../../examples/study/hourglass.yaml
set:
  scenario.mass: '[1 g,'
