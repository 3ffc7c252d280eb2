objects:
  - model: /dev/zero
