# A torus (major radius 8 mm, tube radius 3 mm), first stood up to face the
# viewer (its axis along z), then rotated 20 degrees about x and 20 about y
# (the seed's test object of section 5.3.4), as a dense shaded surface.
display: {preset: mark1-192}   # 192 lines: finer speckle, the shading shows
view: {shading: smooth}
objects:
  - name: torus
    model: {shape: torus, major: 8, minor: 3, segments: 32, sides: 16}
    transform:
      - rotate: {axis: x, deg: 90}   # axis y -> z: the ring faces the viewer
      - rotate: {axis: x, deg: 20}
      - rotate: {axis: y, deg: 20}
      - translate: [0, 0, -35]
    material: {ambient: 0.2, diffuse: 0.7, specular: 0.4, shininess: 30, color: [1, 0.8, 0.4]}
    representation: dense
