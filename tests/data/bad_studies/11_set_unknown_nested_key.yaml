# expect: 5: key 'set.interactions[0].adhesion.fractoin': unknown key (allowed here: model, fraction, distance
case: ../../../examples/study/hourglass.yaml
set:
  scenario.mass: 6 g
  interactions[0].adhesion.fractoin: 0.5
