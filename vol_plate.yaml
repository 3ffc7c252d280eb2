display: {preset: mark1}
objects:
  - model: {shape: plate, size: [6, 41]}
    transform: [{translate: [0, 0, -30]}]
