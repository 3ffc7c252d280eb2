objects:
  - model: {shape: cube, size: 8}
    transform:
      - spin: 30
