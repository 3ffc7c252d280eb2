# The Stanford bunny as a point cloud (representation: points): every
# vertex of Debian's glmark2-data bunny.obj (34835 of them) one point
# source on its nearest scanplane, as point-cloud hologram tools take their
# input.  A cloud has no surface, so it hides nothing (the bunny's back
# shows through its front); the wireframe bar in front of it does occlude
# it (docs/occlude.md, "Point clouds").  A PLY or XYZ scan with an
# intensity or colour channel gives each point its own amplitude.
display: {preset: mark1}
view: {width: 1024, height: 768}
objects:
  - name: bunny
    model: /usr/share/glmark2/models/bunny.obj
    representation: points
    fit: {size_mm: 20, center: [0, 0, -35]}
    material: {color: [0.95, 0.85, 0.7]}
  - name: bar
    model: {shape: box, size: [2, 24, 2]}
    transform: [{rotate: {axis: z, deg: 15}}, {translate: [-2, 0, -18]}]
    material: {color: [0.5, 0.7, 1]}
