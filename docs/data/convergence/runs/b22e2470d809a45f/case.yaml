    adhesion: {model: none}
