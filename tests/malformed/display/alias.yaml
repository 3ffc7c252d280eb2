display:
  samples: &n 1024
  scanplanes: *n
