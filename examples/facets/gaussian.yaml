# Uniform lengths x Gaussian angles, sigma = 22.5 degrees = pi/8 (Appendix
# C.1): E[cos theta] = 0.925797 (eq. C.7).  renormalise: false keeps the
# seed's density (not rescaled to the +-90 degree range); true rescales it.
facets:
  length: {uniform: [1, 16]}
  angle: {gaussian_deg: 22.5, renormalise: false}
  samples: 100000
  seed: 1
