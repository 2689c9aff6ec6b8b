    adhesion: {model: constant, gravity: case, distance: 10 nm, coarse_grain_rule: stress, fraction: 4.999999999999999, coarse_grain: 6}
