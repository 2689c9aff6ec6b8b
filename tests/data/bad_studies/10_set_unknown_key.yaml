# expect: 4: key 'set.scenario.no_such': unknown key (allowed here: type, g_level, gravity_mode
case: ../../../examples/study/hourglass.yaml
levels: [0.17, 1.0]
set: {scenario.no_such: 1}
