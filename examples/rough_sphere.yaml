# A rough sphere (docs/facet.md): radius 8 mm, 48 x 24 faces, 45 mm behind
# the hologram, every face tiled with facets 1-16 um long, Gaussian angles of
# 6 degrees.  Lit from the upper right: each face alone would be a little
# mirror (a disco ball); the roughness spreads each face's reflection over
# ~12 degrees, so the faces near the specular point merge into one
# highlight that moves across the sphere as the eye moves.
display: {preset: mark1}
view: {shading: smooth}
lights:
  - directional: {direction: [0.35, 0.5, 1], intensity: 1}
objects:
  - name: sphere
    model: {shape: sphere, radius: 8, segments: 48, rings: 24}
    transform: [{translate: [0, 0, -45]}]
    representation: microfacet
    facets: {length: {uniform: [1, 16]}, angle: {gaussian_deg: 6}, seed: 1}
