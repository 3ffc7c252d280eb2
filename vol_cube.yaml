display: {preset: mark1}
objects:
  - model: {shape: cube, size: 4}
    transform: [{translate: [0, 3, -30]}]
