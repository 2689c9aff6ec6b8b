    adhesion: {model: constant, gravity: earth, distance: 10 nm, coarse_grain_rule: stress, fraction: 3.5999999999999996, coarse_grain: 6}
