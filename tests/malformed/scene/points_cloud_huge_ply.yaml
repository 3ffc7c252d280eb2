objects:
  - model: ../models/cloud_huge.ply
    representation: points
