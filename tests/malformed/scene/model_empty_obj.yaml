objects:
  - model: ../models/empty.obj
