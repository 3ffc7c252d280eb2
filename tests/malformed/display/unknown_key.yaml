display:
  sample: 1024
