display:
  preset: mark3
