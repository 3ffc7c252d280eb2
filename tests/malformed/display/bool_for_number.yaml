display:
  samples: true
