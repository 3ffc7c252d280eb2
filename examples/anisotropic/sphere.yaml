# A shiny sphere (radius 8 mm, 35 mm behind the hologram) as anisotropic
# points: its highlight follows the eye across the view zone
# (docs/anisotropic.md).  Lit by a point light above, left of and in front of
# it, and a dim fill light from the right.
display: {preset: mark1-192}
lights:
  - ambient: 0.25
  - point: {position: [-60, 45, 60], intensity: 0.9}
  - directional: {direction: [1, 0.2, 0.6], intensity: 0.2}
objects:
  - name: sphere
    model: {shape: sphere, radius: 8, segments: 48, rings: 24}
    transform: [{translate: [0, 0, -35]}]
    material: {ambient: 0.1, diffuse: 0.3, specular: 2, shininess: 30, color: [0.6, 0.7, 1]}
    representation: anisotropic
