shaping:
  gain: 2
