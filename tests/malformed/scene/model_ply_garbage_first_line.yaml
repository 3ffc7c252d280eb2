objects:
  - model: ../models/ply_garbage_first_line.ply
