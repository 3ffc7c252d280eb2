display:
  preset: mark1
