objects:
  - model: ../models/cloud_word.xyz
    representation: points
