objects:
  - model: ../models/bad_utf8.gltf
