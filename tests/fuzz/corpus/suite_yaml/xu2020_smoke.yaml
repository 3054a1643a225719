# papers/002 in CI size (tests/e2e runs it): the ClearGrasp-like scenes of table3.yaml (three copies
# of one object, mixed resting poses, occlusion, a RealSense D435), one frame of each of two
# objects; the paper-equivalent oracle variant beside the fully honest one. It checks that the
# pipeline runs end to end through a suite and reaches the papers/002 section; it is not a
# measurement.
suite: xu2020/smoke
description: >
  Three copies of cup / heart, mixed resting poses, one D435 frame each; xu2020 on oracle masks and
  normals beside the fully honest xu2020/no-normals.
seed: 2020

sensor: {preset: realsense_d435}
render: {samples_per_pixel: 1}

scenes:
  - name: cup
    objects: [cup, cup, cup]
    frames: 1
    table: {size: [1.2, 0.9], texture: wood, color: [0.55, 0.42, 0.30]}
    background: {wall: true, distance: 0.45, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: mixed, region: [[-0.18, -0.12], [0.18, 0.12]], yaw: random, per_frame: true}
    camera: {distance: [0.55, 0.75], elevation_deg: [35, 65], azimuth_deg: [-60, 60], look_at_jitter: 0.05}
  - name: heart
    objects: [heart, heart, heart]
    frames: 1
    table: {size: [1.2, 0.9], texture: wood, color: [0.55, 0.42, 0.30]}
    background: {wall: true, distance: 0.45, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: mixed, region: [[-0.18, -0.12], [0.18, 0.12]], yaw: random, per_frame: true}
    camera: {distance: [0.55, 0.75], elevation_deg: [35, 65], azimuth_deg: [-60, 60], look_at_jitter: 0.05}

variants:
  - xu2020/oracle-mask-oracle-normals
  - xu2020/no-normals

reports:
  title: papers/002 (smoke)
  formats: [md, json]
  references: [papers/002/table1, papers/002/table3]
  sections: [overview, adds, xu2020, timing]
  overlays: 0

expectations:   # every method ran and was scored (no bound on a measurement of four images)
  - variant: xu2020-oracle-mask-oracle-normals
    metric: adds_accuracy
    at_least: 0.0
