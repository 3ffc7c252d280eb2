objects:
  - model: ../models/unknown_type.ply
