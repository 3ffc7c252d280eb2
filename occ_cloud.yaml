display: {preset: mark1-seed}
animation: {frames: 2}
objects:
  - name: cloud
    model: occ_cloud.xyz
    representation: points
    animate: [{translate: [0.5, 0, 0]}]
  - name: plate
    model: {shape: plate, size: [6, 40]}
    transform: [{translate: [0, 0, -15]}]
