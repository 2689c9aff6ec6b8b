# expect: 3: key 'seed_key': scenario.sed: unknown key (allowed here: type, g_level, gravity_mode
case: ../../../examples/study/hourglass.yaml
seed_key: scenario.sed
