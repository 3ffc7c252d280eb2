lights:
  - ambient: 0.5
  - point: {position: [0, 10, 0], intensity: 2}
  - directional: {direction: [0, 0, 1]}
view: {width: 64, height: 48, shading: smooth}
objects:
  - model: {shape: sphere, radius: 3, segments: 8, rings: 4}
    material: {ambient: 0.1, diffuse: 0.8, specular: 0.5, shininess: 30, color: [1, 0, 0]}
    animate: [{rotate: {axis: y, deg: 10}}]
