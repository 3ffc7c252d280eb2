objects:
  - model: ../models/cloud_nul.ply
    representation: points
