objects:
  - model: cloud_only.xyz
