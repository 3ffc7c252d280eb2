# The seed's density test (section 5.1.1) at 2.5 points/mm, all phases
# equal, as in the seed's series (examples/density_test.yaml, docs/dense.md).
display: {preset: mark1}
view: {shading: flat}
lights: [{ambient: 1}]
objects:
  - {name: near_left,  model: {shape: square, size: 6}, transform: [{translate: [-3.5,  7, -20]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 2.5, phase: zero}}
  - {name: near_right, model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  7, -20]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 2.5, phase: zero}}
  - {name: mid_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5,  0, -35]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 2.5, phase: zero}}
  - {name: mid_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5,  0, -35]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 2.5, phase: zero}}
  - {name: far_left,   model: {shape: square, size: 6}, transform: [{translate: [-3.5, -7, -50]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 2.5, phase: zero}}
  - {name: far_right,  model: {shape: square, size: 6}, transform: [{translate: [ 3.5, -7, -50]}], material: {ambient: 1, diffuse: 0, specular: 0}, representation: dense, surface: {density_per_mm: 2.5, phase: zero}}
