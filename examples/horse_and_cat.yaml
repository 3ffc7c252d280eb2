# glmark2's horse and cat (Debian's glmark2-data, /usr/share/glmark2/models;
# not committed here), models of any size and orientation placed with
# `fit:` and `up:` instead of hand-tuned scales.  Both were modelled y-up,
# and Assimp's 3DS reader turns 3DS files from that format's z-up
# convention to y-up, which lays them on their backs: `up: -z` stands them
# up (docs/scene.md, "Models that fit").  Each is fitted to 14 mm and
# centred where it stands; `scanplane info` shows both inside the imaged
# volume.
display: {preset: mark1}
view: {width: 1024, height: 768, shading: smooth}
objects:
  - name: horse
    model: /usr/share/glmark2/models/horse.3ds
    up: -z
    fit: {size_mm: 14, center: [-7, 1, -38]}
    transform: [{rotate: {axis: y, deg: -20, about: [-7, 1, -38]}}]
    material: {color: [0.85, 0.7, 0.5]}
  - name: cat
    model: /usr/share/glmark2/models/cat.3ds
    up: -z
    fit: {size_mm: 14, center: [7.5, -4, -30]}
    transform: [{rotate: {axis: y, deg: 35, about: [7.5, -4, -30]}}]
    material: {color: [0.7, 0.75, 0.85]}
