# The Stanford bunny, 69666 triangles, from Debian's glmark2-data package
# (scripts/install-deps.sh installs it; the model is not committed here).
# Its file spans [-1, 1] x [-0.99, 0.99] x [-0.78, 0.78]: scaled by 10 it is
# 20 mm wide, inside the 32.8 x 25.6 mm Mark I image, 35 mm behind it.
# Triangles only: coplanar neighbours are merged back (few are coplanar).
display: {preset: mark1}
view: {width: 1024, height: 768, shading: smooth}
objects:
  - name: bunny
    model: /usr/share/glmark2/models/bunny.obj
    transform:
      - scale: 10
      - rotate: {axis: y, deg: 20}
      - translate: [0, 0, -35]
    material: {ambient: 0.2, diffuse: 0.75, specular: 0.2, shininess: 15, color: [0.95, 0.85, 0.7]}
