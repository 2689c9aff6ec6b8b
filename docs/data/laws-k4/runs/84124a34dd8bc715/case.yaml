    adhesion: {model: overlap_history, fraction: 0.015, gravity: case, distance: 10 nm, coarse_grain_rule: stress, coefficient: 0.001, coarse_grain: 4}
