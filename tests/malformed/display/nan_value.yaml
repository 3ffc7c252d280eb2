display:
  pitch_mm: .nan
