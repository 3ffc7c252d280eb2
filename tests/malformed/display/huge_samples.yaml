display:
  samples: 1000000000000
