objects:
  - model: /usr/share/assimp/models/OBJ/testpoints.obj
    representation: points
