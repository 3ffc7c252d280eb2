objects:
  - model: ../models/cloud_negative_intensity.xyz
    representation: points
