objects:
  - model: pc_prev.xyz
    representation: points
view: {width: 400, height: 300, volume: false}
