objetcs:
  - model: {shape: cube, size: 8}
