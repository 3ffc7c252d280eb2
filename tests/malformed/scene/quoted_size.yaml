objects:
  - model: {shape: cube, size: "8"}
