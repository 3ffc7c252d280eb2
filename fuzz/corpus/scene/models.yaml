display: {scanplanes: 16, samples: 4096}
objects:
  - name: a
    model: cube.obj
    transform: [{scale: 2}, {translate: [0, 0, -30]}]
  - model: tri.ply
    transform: [{translate: [1, 0, -40]}]
  - model: quad.off
  - model: tet.stl
    representation: wireframe
