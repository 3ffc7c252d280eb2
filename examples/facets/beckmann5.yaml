# Beckmann's five-angle surface (Appendix C.3): each facet advances one unit
# and rises -2, -1, 0, 1 or 2 units with binomial probabilities 1, 4, 6, 4, 1
# (/16): angles atan(k - 3), lengths sqrt(1 + (k - 3)^2), k = 1..5, so
# eta_w = 1, sigma_w^2 = 0, sigma_h^2 = 1.  It fixes the lengths: no 'length:'.
facets:
  angle: {beckmann5: true}
  samples: 100000
  seed: 1
