objects:
  - model: ../models/no_properties.ply
