# expect: 3: key 'materials': define at least one material
time: {end: 1.0e-3, step: 1.0e-6}
materials: {}
interactions: []
