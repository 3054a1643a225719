# The smallest end-to-end run: two glass objects, three Kinect frames each, one variant. It checks
# that every stage works (render -> estimate -> evaluate -> report -> expectations); it is not a
# measurement. The README's test command runs it (tests/e2e/suite_test.cc).
suite: smoke
description: Two glass objects on a uniform table, three Kinect v1 frames each, lysenkov2012.
seed: 7

sensor: {preset: kinect_v1}
render: {samples_per_pixel: 1}

scenes:
  - name: single
    for_each_object: [glass, middle_cup]
    frames: 3
    table: {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
    background: {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
    camera: {distance: [0.9, 1.0], elevation_deg: [35, 50], azimuth_deg: [-30, 30]}

variants:
  - lysenkov2012

reports:
  formats: [md, json, html]
  references: [papers/000/fig8]
  overlays: 2

expectations:
  - variant: lysenkov2012
    metric: success_rate
    at_least: 0.5
