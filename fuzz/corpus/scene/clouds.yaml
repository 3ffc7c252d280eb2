display: {scanplanes: 8, samples: 512}
objects:
  - name: c
    model: cloud.xyz
    representation: points
  - model: cloud.ply
    representation: points
    transform: [{translate: [0, 0, -5]}]
