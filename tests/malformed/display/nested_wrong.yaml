display:
  samples:
    value: 1024
