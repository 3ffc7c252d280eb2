objects:
  - model: no_such_file.obj
