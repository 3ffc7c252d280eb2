display:
  samples: 1024 # À¯
