# The default suite's scenes seen by a RealSense D435 instead of a Kinect v1: the five objects of
# papers/000 section VI-A, one at a time on a uniform table, six viewpoints each (the default's seeds,
# so the same placements and camera poses), lysenkov2012 and its no-plane ablation. The method was
# built for the Kinect's structured light; this asks whether it carries over to active stereo.
# A suite has one camera, so the sensor comparison is two suites: compare with default.yaml.
suite: d435_pose
description: >
  Five transparent objects, one at a time, on a uniform table before a wall, six RealSense D435
  viewpoints each; lysenkov2012 and lysenkov2012/no-plane.
seed: 2012

sensor: {preset: realsense_d435}
render: {samples_per_pixel: 2}
estimate: {every_model: true}   # every model's fit per segment: Fig. 8 and Fig. 9 from one run

scenes:
  - name: pose
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 6
    table: {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
    background: {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
    camera: {distance: [0.85, 1.15], elevation_deg: [30, 60], azimuth_deg: [-60, 60], look_at_jitter: 0.02}

variants:
  - lysenkov2012
  - lysenkov2012/no-plane

reports:
  title: papers/000 section VI-A (small) seen by a RealSense D435
  formats: [md, tex, csv, json, html]
  references: [papers/000/fig8, papers/000/fig9]
  overlays: 4

expectations:
  - variant: lysenkov2012
    metric: success_rate
    at_least: 0.8
  - variant: lysenkov2012
    metric: recognition_rate
    at_least: 0.7
  - variant: lysenkov2012
    metric: mean_abs_translation_error_m
    at_most: 0.01
