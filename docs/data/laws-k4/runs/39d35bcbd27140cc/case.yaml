    adhesion: {model: constant, gravity: earth, distance: 10 nm, coarse_grain_rule: stress, fraction: 2.56, coarse_grain: 4}
