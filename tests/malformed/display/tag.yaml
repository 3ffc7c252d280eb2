display:
  samples: !!int 1024
