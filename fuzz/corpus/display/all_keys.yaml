display:
  preset: mark1-192
  scanplanes: 64
  samples: 32768
  pitch_mm: 0.001
  wavelength_nm: 632.8
  reference_angle_deg: -9.1
  scanplane_spacing_mm: 0.4
  viewer_distance_mm: 600
  falloff: inverse_sqrt_r
  intensity: full
  reference_amplitude: 1
  nyquist: single_sideband
