display:
  samples: -4
