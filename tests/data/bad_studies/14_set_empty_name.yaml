# expect: 4: key 'set.scenario..mass': empty name at character 10 of the path
case: ../../../examples/study/hourglass.yaml
set:
  scenario..mass: 1
