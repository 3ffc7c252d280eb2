objects:
  - model: ../models/nul.obj
