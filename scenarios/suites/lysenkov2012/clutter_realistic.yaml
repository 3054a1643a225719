# papers/000 section VI-C (Fig. 10-12) as clutter.yaml, under the acquisition realism of
# pose_accuracy_realistic.yaml (issue 20, items 2 and 5): the calibrated Kinect (kinect_v1_real), a
# room around the table, models captured as the paper made them (painted, KinectFusion-like scans:
# 2 mm voxels, 24 views at 0.9 m on two rings, resampled into 1,080-point clouds of the whole surface as
# the authors' models are; pose_accuracy_realistic.yaml says why) and the paper's ground-truth error
# (2.3 mm per axis, 4 mm RMS). Scene seeds and viewpoints are clutter.yaml's.
suite: lysenkov2012/clutter_realistic
description: >
  Eight transparent objects (tall glass, small, middle and yellow cups, wine glass, perfume bottle,
  ball and box), one at a time, on a uniform table and on a painting, 20 Kinect v1 viewpoints each
  (papers/000 Fig. 10-12), under kinect_v1_real, in a room, trained on captured models, scored
  against ground truth with the paper's 4 mm systematic error.
seed: 2212

sensor: {preset: kinect_v1_real}
render: {samples_per_pixel: 2}
estimate:
  captured_models: {voxel_size_mm: 2, views: 24, elevation_deg: 30, distance_m: 0.9, base: closed, points: 1080}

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
    room: {table_height_m: 0.75, walls_m: [2.0, 2.0, 3.5, 1.0], height_m: 2.6, furniture: 4}
    ground_truth_bias: {translation_sigma_mm: 2.3}
    sweep: {key: table.texture, factor: background, values: [uniform, painting]}

# The paper's method, and glassbench's beside it (the expectation gates the paper's method only).
variants:
  - lysenkov2012
  - lysenkov2012/glassbench

reports:
  title: papers/000 Fig. 12 reproduced under acquisition realism (uniform vs cluttered background)
  references: [papers/000/fig12]
  overlays: 8

expectations:
  # The paper: 8.25 / 10 grasps on uniform, 8.00 / 10 on clutter.
  - variant: lysenkov2012
    metric: success_rate
    at_least: 0.8
