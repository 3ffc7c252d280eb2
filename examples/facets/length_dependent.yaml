# Angles whose range shrinks with length (eqs. 6.24-6.32): the shortest
# facets anywhere in +-90 degrees, the longest within +-30 degrees,
# theta_m(l) = pi/2 - pi (l - l-) / (3 (l+ - l-)).  No closed form: the
# statistics are integrated numerically.
facets:
  length: {uniform: [1, 16]}
  angle: {length_dependent: true}
  samples: 100000
  seed: 1
