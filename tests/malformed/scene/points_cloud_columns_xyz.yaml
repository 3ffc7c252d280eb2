objects:
  - model: ../models/cloud_columns.xyz
    representation: points
