# The seed's "Tumbling Cubes" (section 4.3): three 8 mm cubes in mutual
# occultation, turning together 5 degrees a frame about a vertical axis
# through their common centre (0, 0, -36).  Same scene as the built-in
# default (sp_scene_default).  Mark I display: 32.8 x 25.6 mm image.
display:
  preset: mark1
animation:
  frames: 12
lights:
  - ambient: 1.0                  # I_amb; each material scales it by its ambient
  - directional: {direction: [-1, 1, 2], intensity: 0.8}
view: {width: 800, height: 600, shading: flat, wireframe: true}
objects:
  - name: cube1
    model: {shape: cube, size: 8}
    transform:                      # first step acts first on the model
      - rotate: {axis: x, deg: 25}
      - rotate: {axis: y, deg: 30}
      - translate: [-5, -2.5, -30]
    animate:                        # applied once per frame, after placement
      - rotate: {axis: y, deg: 5, about: [0, 0, -36]}
    material: {ambient: 0.2, diffuse: 0.7, specular: 0.3, shininess: 20, color: [1, 0.55, 0.45]}
    representation: wireframe
  - name: cube2
    model: {shape: cube, size: 8}
    transform:
      - rotate: {axis: x, deg: -20}
      - rotate: {axis: y, deg: 50}
      - translate: [0.5, 2, -37]
    animate:
      - rotate: {axis: y, deg: 5, about: [0, 0, -36]}
    material: {color: [0.5, 0.9, 0.5]}
  - name: cube3
    model: {shape: cube, size: 8}
    transform:
      - rotate: {axis: x, deg: 35}
      - rotate: {axis: y, deg: -15}
      - translate: [6, -1, -43]
    animate:
      - rotate: {axis: y, deg: 5, about: [0, 0, -36]}
    material: {color: [0.5, 0.65, 1]}
