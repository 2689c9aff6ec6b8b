    adhesion: {model: linear_gravity, a: 7.31e-6, reference_mass: 2.1924e-8, distance: 10 nm, coarse_grain_rule: stress, b: 5e-07, coarse_grain: 4}
