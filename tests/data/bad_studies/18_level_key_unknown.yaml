# expect: 3: key 'level_key': scenario.gravity: unknown key (allowed here: type, g_level, gravity_mode
case: ../../../examples/study/hourglass.yaml
level_key: scenario.gravity
