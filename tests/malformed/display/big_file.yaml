display:
  samples: 1024
  # padding padding padding padding padding padding padding padding padding
