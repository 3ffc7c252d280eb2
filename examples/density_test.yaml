# The seed's density test (section 5.1.1): six 6 mm squares near the centre
# of the imaging volume, normals along the optic axis (facing the viewer),
# at three depths, two squares per depth, evenly lit.  Here at the seed's
# recommended 10 points/mm with random phase (docs/dense.md); the seed's
# series of densities, 1.25 to 320 points/mm with equal phases, is in
# examples/density/ (density_NNN.yaml), with the random-phase cure at 320.
display: {preset: mark1}
view: {shading: flat}
lights: [{ambient: 1}]
objects:
  - {name: near_left,  model: {shape: square, size: 6}, transform: [{translate: [-3.5,  7, -20]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 10, phase: random}}
  - {name: near_right, model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  7, -20]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 10, phase: random}}
  - {name: mid_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5,  0, -35]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 10, phase: random}}
  - {name: mid_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  0, -35]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 10, phase: random}}
  - {name: far_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5, -7, -50]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 10, phase: random}}
  - {name: far_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5, -7, -50]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 10, phase: random}}
