# The real WG Kinect frame's desk (../shared/data/real/wg_transparent_objects_kinect_sample), dressed
# as it is (issue 20, acquisition realism): a tall glass and a cup as its pint glass and plastic
# cup, on a 0.6 m deep desk against a wall whose near edge the camera sees with the floor 0.75 m
# below it; beside them what stands on the real desk at about its place: a keyboard to the right, a
# monitor behind it, a power strip along the wall, a red plastic cup to the left, a yellow pad in
# front, a mouse at the right; a room around the desk (floor, walls, furniture at an office's
# distances). docs/realism.md compares the scene's whole-frame statistics with the real frame's
# (sim_realism_calibration_test.cc asserts them).
name: kinect_glasses_room
objects: [tall_glass, cup]
frames: 4
seed: 7
# The wood top with printed sheets (texture desk), as the real desk's papers.
table: {size: [1.6, 0.6], texture: wood, color: [0.26, 0.044, 0.033]}
background: {wall: true, distance: 0.3, texture: uniform, color: [0.7, 0.7, 0.68]}
lighting: {preset: office}
placement: {pose: upright, region: [[-0.06, -0.03], [0.05, 0.02]], yaw: random}
camera: {distance: [0.82, 0.9], elevation_deg: [50, 60], azimuth_deg: [-20, 20], look_at_jitter: 0.01}
sensor: {preset: kinect_v1}
room: {table_height_m: 0.75, walls_m: [2.0, 2.0, 3.5, 1.0], height_m: 2.6, furniture: 4}
clutter:
  count: [0, 0]
  fixed:
    - {kind: keyboard, at: [0.36, -0.04], yaw_deg: 3}
    - {kind: monitor, at: [0.22, 0.185]}
    - {kind: power_strip, at: [-0.36, 0.255], yaw_deg: 2}
    - {kind: plastic_cup, at: [-0.20, 0.07]}
    - {kind: legal_pad, at: [-0.245, -0.13], yaw_deg: -10}
    - {kind: mouse, at: [0.64, 0.10], yaw_deg: -10}
