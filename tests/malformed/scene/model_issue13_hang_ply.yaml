objects:
  - model: ../models/issue13_hang.ply
