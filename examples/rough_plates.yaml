# Microfacet surfaces (docs/facet.md): three 8 x 6 mm plates facing the
# viewer 40 mm behind the hologram, stacked one above the other, tiled with
# facets 1-16 um long whose angles are Gaussian with a spread of 1 degree
# (top: nearly a mirror), 5 degrees (middle) and 20 degrees (bottom).  The
# light comes from the right (x/z = 0.25, 14 degrees): each plate reflects it
# around the mirror direction, 14 degrees to the left, the smooth one into a
# narrow lobe, the rough ones into wider and wider ones.  In the view sweep
# the top plate lights up only for eyes near x = -150 mm (600 mm away); the
# bottom one glows from most of the view zone.
display: {preset: mark1, nyquist: single_sideband, reference_angle_deg: -9.1}
view: {shading: flat, wireframe: true}
lights:
  - directional: {direction: [0.1, 0.3, 1], intensity: 1}
objects:
  - name: smooth
    model: {shape: plate, size: [8, 6]}
    transform: [{translate: [0, 7, -40]}]
    representation: microfacet
    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 1}, seed: 1}
  - name: rough5
    model: {shape: plate, size: [8, 6]}
    transform: [{translate: [0, 0, -40]}]
    representation: microfacet
    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 5}, seed: 2}
  - name: rough20
    model: {shape: plate, size: [8, 6]}
    transform: [{translate: [0, -7, -40]}]
    representation: microfacet
    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 20}, seed: 3}
