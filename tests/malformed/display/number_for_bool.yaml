display:
  pitch_mm: yes
