objects: 3
