# Two interlocking tori (chain links), dense and shaded: each passes through
# the other's hole, so each occludes the other in some places and is occluded
# by it in others, which only exact occlusion gets right (culling and the
# polygon-plane limit alone, `occlusion: plane`, would show both everywhere).
display: {preset: mark1-192}   # 192 lines: finer speckle, the shading shows
view: {shading: smooth}
lights:
  - ambient: 0.5
  - directional: {direction: [-1, 1.2, 2], intensity: 0.9}
objects:
  - name: upright
    model: {shape: torus, major: 6, minor: 1.6, segments: 48, sides: 16}
    transform:
      - rotate: {axis: x, deg: 90}   # ring in the x-y plane, facing the viewer
      - rotate: {axis: y, deg: 35}
      - translate: [-3, 0, -40]
    material: {ambient: 0.2, diffuse: 0.7, specular: 0.3, shininess: 20, color: [1, 0.75, 0.4]}
    representation: dense
  - name: flat
    model: {shape: torus, major: 6, minor: 1.6, segments: 48, sides: 16}
    transform:
      - rotate: {axis: x, deg: 40}   # ring tipped toward the viewer, through the other's hole
      - rotate: {axis: y, deg: 35}
      - translate: [3, 0, -40]
    material: {ambient: 0.2, diffuse: 0.7, specular: 0.3, shininess: 20, color: [0.5, 0.7, 1]}
    representation: dense
