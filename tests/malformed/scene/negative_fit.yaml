objects:
  - model: {shape: cube, size: 8}
    fit: {size_mm: -3, center: [0, 0, -30]}
