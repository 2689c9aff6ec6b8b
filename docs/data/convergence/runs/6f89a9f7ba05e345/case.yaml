    adhesion: {model: constant, fraction: 2.56, gravity: earth, distance: 10 nm, coarse_grain_rule: bond, coarse_grain: 4}
