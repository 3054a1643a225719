# The classical baselines beside papers/000 (issue 14): the same scenes of transparent, partly
# transparent and opaque textured objects, one at a time on a uniform table, seen by a Kinect v1;
# every method looks for all seven objects in every image. What it shows (docs/reproductions/
# baselines.md): the depth methods (depth_icp, ppf) find the opaque boxes and lose the glass,
# whose depth the sensor does not measure; lysenkov2012 finds the glass from that very loss and
# nothing on the opaque objects, whose depth is complete; linemod (templates learned from the train
# split) finds the textured boxes and loses the glass, where gradients and depth normals are those
# of the background seen through it.
suite: baselines
description: >
  Seven objects (two glasses, two partly transparent bottles, three printed boxes), one at a time,
  ten Kinect v1 viewpoints each; lysenkov2012, depth_icp, ppf and linemod side by side (linemod
  trained on a train split of 3 x 24 views of each object alone).
seed: 1401

sensor: {preset: kinect_v1}
render: {samples_per_pixel: 2}
# linemod's templates: three rings of 24 views (15 deg apart, LINEMOD's usual step) of each object
# alone, spanning the test views' elevations at the middle of their distances (yaw is random in the
# test scenes, so all round).
train: {elevation_deg: [30, 45, 60], azimuths: 24, distance: 1.0}

scenes:
  - name: single
    for_each_object: [glass, wine_glass, perfume_bottle, labelled_bottle, cereal_box, cup_noodle, milk_box_1]
    frames: 10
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

expectations:
  - variant: depth-icp
    metric: adds_accuracy
    at_least: 0.3
  - variant: lysenkov2012
    metric: success_rate
    at_least: 0.2
  - variant: linemod      # 0.54 [0.43, 0.65] in session 8 (boxes and the labelled bottle, no glass)
    metric: success_rate
    at_least: 0.3
