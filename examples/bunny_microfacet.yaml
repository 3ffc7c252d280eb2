# The Stanford bunny (as examples/bunny.yaml: Debian's glmark2-data, scaled
# to 20 mm, 35 mm behind the hologram) as a microfacet surface: each of its
# ~69000 faces, where a scanplane cuts it, is tiled with facets 4-24 um long
# (a linear length density, the longest twice as likely as the shortest)
# whose angle range shrinks with length (+-90 degrees for the shortest,
# +-30 for the longest).  Lit from the front right; the facets are occluded
# by the bunny's own faces.  About 8e4 facets (20 s a frame on 2 cores).
display: {preset: mark1}
view: {width: 1024, height: 768, shading: smooth}
lights:
  - directional: {direction: [0.3, 0.4, 1], intensity: 1}
objects:
  - name: bunny
    model: /usr/share/glmark2/models/bunny.obj
    transform:
      - scale: 10
      - rotate: {axis: y, deg: 20}
      - translate: [0, 0, -35]
    material: {ambient: 0.2, diffuse: 0.75, specular: 0.2, shininess: 15, color: [0.95, 0.85, 0.7]}
    representation: microfacet
    facets: {length: {linear: {range: [4, 24], ratio: 2}}, angle: {length_dependent: true}, seed: 1}
