# The baselines suite in CI size (tests/e2e runs it): one object of each class, two frames each.
# It checks that every method runs end to end through a suite; it is not a measurement (see
# baselines.yaml).
suite: baselines_smoke
description: >
  A glass, a labelled bottle and a milk carton, two Kinect v1 viewpoints each; lysenkov2012,
  depth_icp, ppf and linemod (trained on a train split of 2 x 16 views of each object alone).
seed: 1401

sensor: {preset: kinect_v1}
render: {samples_per_pixel: 1}
# linemod's templates: two rings of 16 views (22.5 deg apart) of each object alone, at the middle of
# the test views' distances and elevations (yaw is random in the test scenes, so all round).
train: {elevation_deg: [35, 55], azimuths: 16, distance: 1.0}

scenes:
  - name: single
    for_each_object: [glass, labelled_bottle, milk_box_1]
    frames: 2
    table: {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
    background: {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
    camera: {distance: [0.85, 1.15], elevation_deg: [30, 60], azimuth_deg: [-60, 60], look_at_jitter: 0.02}

variants:
  - lysenkov2012
  - depth_icp
  - ppf
  - linemod

reports:
  title: Baselines beside papers/000 on glass, partly transparent and opaque objects
  formats: [md, tex, csv, json, html]
  sections: [overview, bop, pose_accuracy, adds, timing]
  overlays: 4

expectations:   # every method ran and was scored (no bound on a measurement of six images)
  - variant: depth-icp
    metric: adds_accuracy
    at_least: 0.0
  - variant: linemod
    metric: adds_accuracy
    at_least: 0.0
