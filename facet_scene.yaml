display: {scanplanes: 3, samples: 16384, nyquist: single_sideband,
          reference_angle_deg: -9.1, viewer_distance_mm: 600}
lights:
  - directional: {direction: [0.087488663525924007, 0, 1], intensity: 1}
objects:
  - model: {shape: plate, size: [4, 1.2]}
    transform: [{translate: [0, 0, -30]}]
    representation: microfacet
    facets: {length: {uniform: [2, 12]}, angle: {gaussian_deg: 3}, seed: 7}
