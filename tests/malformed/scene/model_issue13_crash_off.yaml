objects:
  - model: ../models/issue13_crash.off
