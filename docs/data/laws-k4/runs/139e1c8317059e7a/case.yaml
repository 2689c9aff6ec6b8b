    adhesion: {model: constant, gravity: case, distance: 10 nm, coarse_grain_rule: stress, fraction: 10, coarse_grain: 4}
