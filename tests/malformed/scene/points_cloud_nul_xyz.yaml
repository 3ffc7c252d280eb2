objects:
  - model: ../models/cloud_nul.xyz
    representation: points
