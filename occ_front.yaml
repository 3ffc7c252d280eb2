display: {preset: mark1-seed}
objects:
  - {model: {shape: cube, size: 8}, transform: [{translate: [0, 0, -30]}]}
