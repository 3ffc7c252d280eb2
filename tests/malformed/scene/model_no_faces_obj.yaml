objects:
  - model: ../models/no_faces.obj
