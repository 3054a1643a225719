# papers/000 section VI-C (Fig. 10-12): the eight grasping objects, one at a time, on a uniform
# table and on a painting lying on the table ("challenging background with non-transparent
# clutter"), Kinect v1. The paper counts successful robot grasps out of 10 attempts per object and
# background; a simulator has no gripper, so the measure here is the pose success the grasp needs
# (te < 2 cm), over 20 viewpoints per object and background. The paper's point is that its results
# "don't change with different backgrounds" because segmentation comes from the depth map.
suite: lysenkov2012/clutter
description: >
  Eight transparent objects (tall glass, small, middle and yellow cups, wine glass, perfume bottle,
  ball and box), one at a time, on a uniform table and on a painting, 20 Kinect v1 viewpoints each
  (papers/000 Fig. 10-12).
seed: 2212

sensor: {preset: kinect_v1}
render: {samples_per_pixel: 2}

scenes:
  - name: grasp
    for_each_object: [tall_glass, small_cup, middle_cup, wine_glass, yellow_cup, perfume_bottle,
                      perfume_ball, perfume_box]
    frames: 20
    table: {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
    background: {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
    camera: {distance: [0.85, 1.1], elevation_deg: [35, 60], azimuth_deg: [-45, 45], look_at_jitter: 0.02}
    sweep: {key: table.texture, factor: background, values: [uniform, painting]}

# Both methods, as in clutter_realistic.yaml: the paper's and glassbench's.
variants:
  - lysenkov2012
  - lysenkov2012/glassbench

reports:
  title: papers/000 Fig. 12 reproduced (uniform vs cluttered background)
  references: [papers/000/fig12]
  overlays: 8

expectations:
  # The paper: 8.25 / 10 grasps on uniform, 8.00 / 10 on clutter.
  - variant: lysenkov2012
    metric: success_rate
    at_least: 0.8
