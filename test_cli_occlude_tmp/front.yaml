objects:
  - name: nosy
    model: {shape: cube, size: 4}
    transform: [{translate: [0, 0, 1]}]
