objects:
  - model: {shape: cubee, size: 8}
