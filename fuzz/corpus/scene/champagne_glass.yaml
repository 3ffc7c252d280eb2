# A champagne glass (seed section 4.3): a profile [r, y] (mm) revolved about
# y, with its stem tipped slightly forward (10 degrees toward the viewer) so
# that moving sideways makes the lip's front and back edges slide.  A solid
# shaded surface (docs/dense.md); the bowl is open at the lip, so it is not a
# closed model: backface_cull is off and both sides are shaded, the inside of
# the bowl seen over the lip lit as the side that faces the viewer.
# The profile runs from the centre of the foot outward, up the stem and out
# to the lip; the outside is on the right of the profile walked in order.
display: {preset: mark1-192}   # 192 lines: finer speckle, the shading shows
lights:
  - ambient: 0.8
  - directional: {direction: [-1, 1.5, 2], intensity: 0.7}
  - point: {position: [30, 20, 40], intensity: 0.4}
view: {shading: smooth}
objects:
  - name: glass
    model:
      shape: revolve
      segments: 24
      profile:
        - [0.0, -10.0]   # foot, underside centre (flat disc: one 24-gon)
        - [5.0, -10.0]
        - [5.0, -9.6]
        - [1.2, -9.0]
        - [0.5, -8.0]    # stem
        - [0.5, -1.5]
        - [1.5, -0.5]    # bowl
        - [3.5, 1.0]
        - [5.0, 3.5]
        - [5.8, 6.5]
        - [6.0, 10.0]    # lip (open)
    transform:
      - rotate: {axis: x, deg: 10}   # +x rotation turns +y toward +z: forward
      - translate: [0, 0, -35]
    material: {ambient: 0.2, diffuse: 0.5, specular: 0.8, shininess: 60, color: [0.9, 0.95, 1]}
    representation: dense
    surface: {density_per_mm: 10, normals: smooth, backface_cull: false}
