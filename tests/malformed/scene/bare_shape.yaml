objects:
  - model: torus
