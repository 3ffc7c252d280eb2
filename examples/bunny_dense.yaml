# The Stanford bunny as a solid shaded surface (docs/dense.md): points packed
# at 10 per mm along every face's cross-section with each scanplane, Phong
# normals, shaded with eq. 2.1 from the view-zone centre, culled over the
# view zone and occluded exactly.  The model is glmark2-data's bunny.obj
# (69666 triangles, installed by scripts/install-deps.sh, not committed).
display: {preset: mark1-192}   # 192 lines: finer speckle, the shading shows
view: {width: 1024, height: 768, shading: smooth}
lights:
  - ambient: 0.5
  - directional: {direction: [-1, 1, 2], intensity: 0.9}
objects:
  - name: bunny
    model: /usr/share/glmark2/models/bunny.obj
    transform:
      - scale: 10
      - rotate: {axis: y, deg: 20}
      - translate: [0, 0, -35]
    material: {ambient: 0.2, diffuse: 0.75, specular: 0.2, shininess: 15, color: [0.95, 0.85, 0.7]}
    representation: dense
    surface: {density_per_mm: 10, normals: smooth}
