# expect: 3: key 'centrifuge.radius_key': scenario.radious: unknown key (allowed here: type, g_level, gravity_mode
case: ../../../examples/study/hourglass.yaml
centrifuge: {level: 0.38, radius: 0.5 m, radius_key: scenario.radious}
