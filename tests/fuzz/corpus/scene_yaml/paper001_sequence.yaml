# papers/001's trial (specs/001.md section 1): a static scene of glass and opaque objects seen by a
# RealSense D435 along a planned path with known motion. Image 0 is the reference view (0.6 m from
# the objects at 45 deg elevation; the targets file names it alone), images 1-4 the detection
# burst (1 cm steps along the camera's x, orientation held: the reference view is the burst's
# start), images 5-7 the side views (optical axis horizontal at 8 cm above the table, azimuths -10,
# 0, +10 deg, 0.6 m away). scene_meta.json records each image's role; `glassbench inspect` shows
# them with the cameras. The objects: two glasses, an opaque cube and a black IR-absorbing mug
# (opaque without depth: papers/001's hard case); the IR camera writes its own image (ir_pattern/:
# dots, ambient, noise, from its own pose beside the RGB camera) for the RGB-IR contour stereo.
name: paper001_sequence
objects: [goblet, beaker, wooden_cube, black_mug]
seed: 2001
table: {size: [1.2, 0.8], texture: wood}
background: {wall: true, distance: 0.5, texture: painting}
placement: {region: [[-0.14, -0.1], [0.14, 0.1]], min_gap: 0.015}
sensor: {preset: realsense_d435, ir_camera: {image: true}}
camera:
  segments:
    - {path: fixed, eye: [0, -0.4243, 0.4843], target: [0, 0, 0.06], role: reference}
    - {path: burst, frames: 4, eye: [0.01, -0.4243, 0.4843], target: [0.01, 0, 0.06], step: 0.01,
       axis: [1, 0, 0], role: detect}
    - path: views
      role: locate
      views:
        - {eye: [-0.1042, -0.5909, 0.08], target: [0, 0, 0.08]}
        - {eye: [0, -0.6, 0.08], target: [0, 0, 0.08]}
        - {eye: [0.1042, -0.5909, 0.08], target: [0, 0, 0.08]}
