objects:
  - model: bad.ply
  - model: huge.off
