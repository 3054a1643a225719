# The default suite (scenarios/suites/default.yaml) with the Kinect's depth from depth model B
# (sensor.depth_model: b, depth_model_b.h: the IR camera's image of the dot pattern correlated
# against the memorised reference plane as the sensor does) in place of model A: the same scenes,
# seeds and variants, so that the two runs compare frame by frame (docs/suites.md, "Depth model
# B"). No expectations: what the paper's gates say under model B is the measurement.
suite: lysenkov2012_depth_model_b
description: >
  The default suite under depth model B: five transparent objects, one at a time, on a uniform
  table before a wall, eight Kinect v1 viewpoints each, the Kinect's depth matched against its
  reference pattern; lysenkov2012, lysenkov2012/glassbench and lysenkov2012/no-plane.
seed: 2012

sensor: {preset: kinect_v1, depth_model: b}
render: {samples_per_pixel: 2}
# Every model's fit per segment: Fig. 8 and Fig. 9 from one run. Both methods write a model's fit
# only where that model alone would have been recognised (every_model_alone: the paper's Fig. 8
# estimated each object with its own model only; lysenkov2012's default, set here for /glassbench).
estimate: {every_model: true}

scenes:
  - name: pose
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 8
    table: {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
    background: {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
    camera: {distance: [0.85, 1.15], elevation_deg: [30, 60], azimuth_deg: [-60, 60], look_at_jitter: 0.02}

variants:
  - lysenkov2012
  - name: lysenkov2012/glassbench   # under the paper's Fig. 8 protocol too, so the two compare fairly
    options: {every_model_alone: true}
  - lysenkov2012/no-plane

reports:
  title: glassbench default suite under depth model B (papers/000 section VI-A, small)
  formats: [md, tex, csv, json, html]
  references: [papers/000/fig8, papers/000/fig9]
  overlays: 4
