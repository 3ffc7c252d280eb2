objects:
  - model: /dev/zero
    representation: points
