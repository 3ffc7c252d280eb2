# Uniform lengths on [1, 16] x uniform angles on [-90, 90] degrees (the
# seed's eqs. 6.18-6.23): eta_w = (l+ + l-)/pi, sigma_h^2 = E[l^2]/2 = 45.5.
facets:
  length: {uniform: [1, 16]}
  angle: {uniform_deg: [-90, 90]}
  samples: 100000
  seed: 1
