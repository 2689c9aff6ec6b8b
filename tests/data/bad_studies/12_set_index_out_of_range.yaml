# expect: 4: key 'set.interactions[7].restitution': interactions[7]: index 7 is out of range (interactions has 2 entries)
case: ../../../examples/study/hourglass.yaml
set:
  interactions[7].restitution: 0.5
