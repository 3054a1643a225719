# The real WG Kinect frame (../shared/data/real/wg_transparent_objects_kinect_sample) as seen: its
# desk, its things at their places and its camera, all measured from the frame's own depth by
# `scripts/wg_desk_view.py` (the desk plane fitted to the depth: the camera 0.684 m above the desk,
# its axis 55.7 deg below it, rolled as the real one; the desk 0.838 m deep from its near edge to
# the back wall, a side wall at its left end; each thing's pixel carried along its camera ray to
# the desk). The glasses stand where the authors' implementation puts them on the frame (the
# sample's README: an estimate, not ground truth). The monitor's origin lies 25 mm behind the
# middle of its V-shaped foot (the pixel marked). Every frame is the same view (noise realisations
# of one frame): docs/realism.md compares its statistics with the real frame's, pixel by pixel
# where the depth is compared (sim_realism_calibration_test.cc). kinect_glasses_room.yaml is the
# same desk seen from random viewpoints around the glasses, on which the presets were set.
name: kinect_wg_desk
objects: [tall_glass, cup]
frames: 2
seed: 7
table: {size: [1.5, 0.838], texture: wood, color: [0.26, 0.044, 0.033]}
background: {wall: true, distance: 0.419, texture: uniform, color: [0.7, 0.7, 0.68]}
lighting: {preset: office}
placement: {pose: upright, at: [[-0.1296, -0.1265], [-0.1725, -0.2050]], yaw: random}
camera:
  path: fixed
  eye: [-0.0597, -0.6612, 0.6844]
  target: [-0.1419, -0.2015, 0.0]
  up: [0.1478, 0.8291, 0.5392]
sensor: {preset: kinect_v1}
room: {table_height_m: 0.75, walls_m: [0.75, 2.0, 3.5, 1.0], height_m: 2.6, furniture: 4}
clutter:
  count: [0, 0]
  fixed:
    - {kind: keyboard_palm_rest, at: [0.0772, -0.3086], yaw_deg: -2}
    - {kind: monitor_v_foot, at: [0.1503, 0.1286], yaw_deg: -3}
    - {kind: power_strip, at: [-0.4456, 0.2227], yaw_deg: 4.5}
    - {kind: plastic_cup, at: [-0.4181, -0.1348]}
    - {kind: bowl, at: [-0.2940, -0.0451]}
    - {kind: foam_cube, at: [-0.5369, -0.2044], yaw_deg: 25}
    - {kind: legal_pad, at: [-0.2858, -0.3388], yaw_deg: 31}
    - {kind: phone, at: [-0.2808, -0.3420], yaw_deg: 80, height_m: 0.006}
    - {kind: glossy_mouse, at: [0.2960, -0.1636], yaw_deg: -10}
