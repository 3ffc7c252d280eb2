display:
  name: í €
