# expect: 4: key 'set.scenario.g_level.x': scenario.g_level is a value, not a mapping: no key 'x'
case: ../../../examples/study/hourglass.yaml
set:
  scenario.g_level.x: 1
