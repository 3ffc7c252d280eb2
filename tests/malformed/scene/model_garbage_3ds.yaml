objects:
  - model: ../models/garbage.3ds
