objects:
  - model: ../models/huge.off
