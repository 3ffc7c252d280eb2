display: {scanplanes: 3, samples: 16384}
objects:
  - model: {shape: plate, size: [4, 1.2]}
    transform: [{translate: [0.5, 0, -30]}]
    representation: microfacet
  - model: {shape: plate, size: [6, 1.2]}
    transform: [{translate: [-1, 0, -50]}]
