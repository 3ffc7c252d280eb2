# A linear length density on [1, 16] on which the largest facets are four
# times as likely as the smallest (Appendix C.2, eq. C.13) x uniform angles.
facets:
  length: {linear: {range: [1, 16], ratio: 4}}
  angle: {uniform_deg: [-90, 90]}
  samples: 100000
  seed: 1
