# The seed's density test (section 5.1.1): six 6 mm squares near the centre
# of the imaging volume, normals along the optic axis (facing the viewer),
# at three depths, two squares per depth.  The seed varied the point
# density (1.25 points/mm doubled in successive images); that is a property
# of the dense representation of a later stage, so `representation:` here
# stays wireframe until dense points land.
display: {preset: mark1}
view: {shading: flat, wireframe: true}
objects:
  - {name: near_left,  model: {shape: square, size: 6}, transform: [{translate: [-3.5,  7, -20]}]}
  - {name: near_right, model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  7, -20]}]}
  - {name: mid_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5,  0, -35]}]}
  - {name: mid_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  0, -35]}]}
  - {name: far_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5, -7, -50]}]}
  - {name: far_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5, -7, -50]}]}
