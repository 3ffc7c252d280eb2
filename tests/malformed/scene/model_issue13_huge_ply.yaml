objects:
  - model: ../models/issue13_huge.ply
