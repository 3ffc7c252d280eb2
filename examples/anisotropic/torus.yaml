# The seed's test object of section 5.3.4 as anisotropic points: a torus
# (major radius 8 mm, tube radius 3 mm) stood up to face the viewer, then
# rotated 20 degrees about x and 20 about y, lit mostly from behind,
# slightly left of and above it (the seed's "coordinate-system mishap").
# Glints appear near the silhouette, on the outside of the ring and in the
# hole, and move across the surface as the eye moves (docs/anisotropic.md).
display: {preset: mark1-192}   # 192 lines: finer speckle, the shading shows
view: {shading: smooth}
lights:
  - ambient: 0.3
  - point: {position: [-25, 20, -130], intensity: 1.0}
  - directional: {direction: [0, 0.3, 1], intensity: 0.1}    # a faint front fill
objects:
  - name: torus
    model: {shape: torus, major: 8, minor: 3, segments: 48, sides: 24}
    transform:
      - rotate: {axis: x, deg: 90}   # axis y -> z: the ring faces the viewer
      - rotate: {axis: x, deg: 20}
      - rotate: {axis: y, deg: 20}
      - translate: [0, 0, -35]
    material: {ambient: 0.3, diffuse: 0.4, specular: 2.5, shininess: 20, color: [1, 0.8, 0.4]}
    representation: anisotropic
    surface: {normals: smooth}
