# The seed's density test at 320 points/mm with random phases: the cure of
# section 5.1.1 (compare density_320.yaml, whose view sweep loses the
# squares away from the centre of the view zone).
display: {preset: mark1}
view: {shading: flat}
lights: [{ambient: 1}]
objects:
  - {name: near_left,  model: {shape: square, size: 6}, transform: [{translate: [-3.5,  7, -20]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 320, phase: random}}
  - {name: near_right, model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  7, -20]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 320, phase: random}}
  - {name: mid_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5,  0, -35]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 320, phase: random}}
  - {name: mid_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  0, -35]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 320, phase: random}}
  - {name: far_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5, -7, -50]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 320, phase: random}}
  - {name: far_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5, -7, -50]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 320, phase: random}}
