objects:
  - model: ../models/cloud_nan_intensity.ply
    representation: points
