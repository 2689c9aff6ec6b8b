# expect: 4: key 'set.scenario.coarse_grain': must be in [1, 100] (diameters x k, same total mass)
case: ../../../examples/study/hourglass.yaml
set:
  scenario.coarse_grain: -2
