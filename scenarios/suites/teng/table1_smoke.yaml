# papers/004 Table I in CI size (tests/e2e runs it): one clutter of three printed boxes touching
# each other, two Kinect v1 frames; teng_surface trained on a train split of 2 x 3 views of each
# box alone, with a 64-word vocabulary (the paper's setting is 256, scenarios/suites/teng/
# table1.yaml). It checks that the method runs end to end through a suite and that its segment
# side file reaches the report; it is not a measurement.
suite: teng/table1_smoke
description: >
  Three printed boxes (cereal box, cup noodle, milk box 1) touching in clutter, two Kinect v1
  frames; teng_surface beside depth_icp.
seed: 2014

sensor: {preset: kinect_v1}
render: {samples_per_pixel: 1}
train: {elevation_deg: [25, 45], azimuths: 3, distance: 0.9}

scenes:
  - name: clutter
    objects: [cereal_box, cup_noodle, milk_box_1]
    frames: 2
    table: {size: [1.2, 0.8], texture: wood, color: [0.55, 0.40, 0.25]}
    background: {wall: true, distance: 0.45, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: upright, region: [[-0.2, -0.15], [0.2, 0.15]], yaw: random, footprint: hull, min_gap: 0, contact: true}
    camera: {distance: [0.85, 1.0], elevation_deg: [25, 40], azimuth_deg: [-30, 30], look_at_jitter: 0.02}

variants:
  - name: teng_surface
    options: {vocabulary_size: 64}
  - depth_icp

reports:
  title: papers/004 Table I (smoke)
  formats: [md, json]
  references: [papers/004/table1]
  sections: [overview, detection, teng, timing]
  overlays: 0

expectations:   # every method ran and was scored (no bound on a measurement of two images)
  - variant: teng-surface
    metric: adds_accuracy
    at_least: 0.0
