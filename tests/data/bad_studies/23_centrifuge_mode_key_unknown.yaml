# expect: 6: key 'centrifuge.mode_key': scenario.gravity_mod: unknown key (allowed here: type, g_level, gravity_mode
case: ../../../examples/study/hourglass.yaml
centrifuge:
  level: 0.38
  radius: 0.5 m
  mode_key: scenario.gravity_mod
