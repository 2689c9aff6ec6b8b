    adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case, coarse_grain: 6}
