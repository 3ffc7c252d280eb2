# The seed's worked discrete example (section 6.3.2, eqs. 6.37-6.44): nine
# facet sizes spaced exponentially, l_i = 2^((i-1)/2), i = 1..9 (1 to 16),
# all equally likely; seventeen angles theta_k = pi (k - 9) / 16 (every
# 11.25 degrees from -90 to 90) with relative likelihoods 1 + (k - 9)^2 / 16,
# so that +-90 degrees is five times as likely as 0.  The seed finds
# eta_h = 0, eta_w = 2.422 and sigma_h^2 = 40.50 (eqs. 6.41-6.43):
#   scanplane facets examples/facets/seed_6_3_2.yaml
facets:
  length:
    discrete:
      values: [1, 1.4142135623730951, 2, 2.8284271247461903, 4, 5.656854249492381,
               8, 11.313708498984761, 16]
      weights: [1, 1, 1, 1, 1, 1, 1, 1, 1]
  angle:
    discrete_deg:
      values: [-90, -78.75, -67.5, -56.25, -45, -33.75, -22.5, -11.25, 0,
               11.25, 22.5, 33.75, 45, 56.25, 67.5, 78.75, 90]
      weights: [5, 4.0625, 3.25, 2.5625, 2, 1.5625, 1.25, 1.0625, 1,
                1.0625, 1.25, 1.5625, 2, 2.5625, 3.25, 4.0625, 5]
  samples: 100000
  seed: 1
