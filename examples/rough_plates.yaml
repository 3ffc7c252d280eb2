# Microfacet surfaces at three roughnesses (docs/facet.md): three 8 x 6 mm
# plates facing the viewer 40 mm behind the hologram, one above the other,
# tiled with facets 1-16 um long whose angles are Gaussian with a spread of
# 0.25 degree (top: nearly a mirror), 1.5 degrees (middle) and 6 degrees
# (bottom).  The light comes from 5.6 degrees to the right: each plate
# reflects it around the mirror direction, toward an eye 63 mm left of the
# centre (600 mm away), the smooth plate into a narrow lobe (~2 sigma: 5 mm
# wide there), the rough ones into wider and wider ones.  In the view sweep
# (render's view_0000.gif, or `scanplane view ... --sweep 7`) the top plate
# is lit only for the eye at -63 mm, the bottom one for every eye.
display: {preset: mark1}
view: {shading: flat, wireframe: true}
lights:
  - directional: {direction: [0.0985, 0, 1], intensity: 1}
objects:
  - name: smooth
    model: {shape: plate, size: [8, 6]}
    transform: [{translate: [0, 7, -40]}]
    representation: microfacet
    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 0.25}, seed: 1}
  - name: rough1_5
    model: {shape: plate, size: [8, 6]}
    transform: [{translate: [0, 0, -40]}]
    representation: microfacet
    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 1.5}, seed: 2}
  - name: rough6
    model: {shape: plate, size: [8, 6]}
    transform: [{translate: [0, -7, -40]}]
    representation: microfacet
    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 6}, seed: 3}
