# The Stanford bunny with a specular material as anisotropic points: the
# dense surface of examples/bunny_dense.yaml whose amplitudes follow the
# eye, so its highlights slide over the fur as the viewer moves
# (docs/anisotropic.md).  The model is glmark2-data's bunny.obj (installed
# by scripts/install-deps.sh, not committed).
display: {preset: mark1-192}
view: {width: 1024, height: 768, shading: smooth}
lights:
  - ambient: 0.2
  - point: {position: [-40, 40, 40], intensity: 0.9}
  - directional: {direction: [1, 0.5, 1], intensity: 0.2}
objects:
  - name: bunny
    model: /usr/share/glmark2/models/bunny.obj
    transform:
      - scale: 10
      - rotate: {axis: y, deg: 20}
      - translate: [0, 0, -35]
    material: {ambient: 0.1, diffuse: 0.2, specular: 2.5, shininess: 12, color: [0.95, 0.85, 0.7]}
    representation: anisotropic
    surface: {density_per_mm: 10, normals: smooth}
