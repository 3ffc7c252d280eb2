objects:
  - model: no_such_cloud.xyz
    representation: points
