objects:
  - model: /usr/share/glmark2/models/cat.3ds
    up: 'z'
