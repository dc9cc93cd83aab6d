, task]
campaign:
  trials: 2
