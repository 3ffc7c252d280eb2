display:
  samples: 1024
