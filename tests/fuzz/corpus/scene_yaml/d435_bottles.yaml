# Transparent plastic bottles and a glass on a table seen by a RealSense D435 from 0.45-0.7 m, like
# the real frames of ../shared/data/real/cleargrasp_real_val_d435 (papers/002's setting): there the
# mean ground-truth depth over the objects is 0.51-0.68 m, the camera looks down at about 35-55 deg,
# more than half of the bottles and glasses lie on their side, they stand 5-15 cm apart, and a wall
# closes the table on one side. tests/unit/sim_realism_test.cc compares its 4 frames, pooled, with the
# four real frames (docs/realism.md).
name: d435_bottles
objects: [plastic_bottle, plastic_bottle, plastic_bottle, cup]
frames: 4
seed: 11
table: {size: [1.2, 0.8], texture: painting, color: [0.5, 0.5, 0.5]}
background: {wall: true, distance: 0.4, texture: uniform, color: [0.8, 0.8, 0.78]}
lighting: {preset: office}
placement: {pose: mixed, lying_probability: 0.4, region: [[-0.18, -0.12], [0.18, 0.12]], yaw: random}
camera: {distance: [0.45, 0.7], elevation_deg: [35, 55], azimuth_deg: [-45, 45], look_at_jitter: 0.02}
sensor: {preset: realsense_d435}
