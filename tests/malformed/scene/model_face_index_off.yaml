objects:
  - model: ../models/face_index.off
