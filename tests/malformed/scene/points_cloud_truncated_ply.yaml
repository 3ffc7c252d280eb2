objects:
  - model: ../models/cloud_truncated.ply
    representation: points
