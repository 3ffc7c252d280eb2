objects:
  - model: ../models/cloud_nan.xyz
    representation: points
