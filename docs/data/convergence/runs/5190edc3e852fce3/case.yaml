    adhesion: {model: constant, fraction: 2.56, gravity: earth, distance: 10 nm, coarse_grain_rule: stress, coarse_grain: 3}
