# papers/000 section VI-A (Fig. 7-9) as pose_accuracy.yaml, with what the paper's experiment had and
# the plain simulation did not (issue 20, items 2 and 5): the calibrated Kinect (kinect_v1_real:
# RGB chain, registration, opaque-surface depth failures, 0.67 m near limit; docs/realism.md), a room
# around the table (floor 0.75 m below it, walls, furniture: depth beyond the table comes from there),
# models captured as the paper captured them (section IV: the objects painted, scanned with
# KinectFusion; "the silhouette model is a 3D point cloud of the whole object surface": 2 mm voxels,
# 24 views at 0.9 m on each of two rings, the scan resampled into 1,080 evenly spaced points as the
# authors' own models are, trainObject_*.ply of the WG sample: 1,076 and 1,081 points, 4.8-5.5 mm
# apart, bases closed; no scale error, none being known) instead of the exact meshes, and the paper's ground-truth
# error (section VI-A: "a systematic error of about 4 millimeters"): a per-placement offset of 2.3 mm
# per axis, 4 mm RMS in 3-D. Scene seeds and viewpoints are pose_accuracy.yaml's, so the two compare
# frame by frame. docs/reproductions/lysenkov2012.md has the tables.
suite: lysenkov2012/pose_accuracy_realistic
description: >
  pose_accuracy under kinect_v1_real, in a room, trained on captured (KinectFusion-like) models,
  scored against ground truth with the paper's 4 mm systematic error (papers/000 section VI-A).
seed: 2012

sensor: {preset: kinect_v1_real}
render: {samples_per_pixel: 2}
# Fig. 8 (each model's pose given its identity) and Fig. 9 in one run. The paper estimated Fig. 8's
# poses with each object's own model alone: every_model_alone (lysenkov2012's default, set here for
# lysenkov2012/glassbench too) writes a model's fit only where that model alone would have been
# recognised, so neither method gets a pose the paper's protocol would not have given.
estimate:
  every_model: true
  captured_models: {voxel_size_mm: 2, views: 24, elevation_deg: 30, distance_m: 0.9, base: closed, points: 1080}

scenes:
  - name: pose
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 100
    table: {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
    background: {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: {preset: office}
    placement: {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
    camera: {distance: [0.85, 1.15], elevation_deg: [30, 60], azimuth_deg: [-60, 60], look_at_jitter: 0.02}
    room: {table_height_m: 0.75, walls_m: [2.0, 2.0, 3.5, 1.0], height_m: 2.6, furniture: 4}
    ground_truth_bias: {translation_sigma_mm: 2.3}

variants:
  - lysenkov2012
  - name: lysenkov2012/glassbench
    options: {every_model_alone: true}

reports:
  title: papers/000 section VI-A reproduced under acquisition realism (kinect_v1_real, room, captured models, biased ground truth)
  references: [papers/000/fig8, papers/000/fig9]
  overlays: 6

# The paper's own level less the sampling margin of 100 frames per object (a method at that level
# fails each gate with a probability under 5 %, binomial): per-object success 0.94 (Fig. 8's lowest)
# -> 0.90; recognition 0.67 (Fig. 9's mean diagonal) over 500 images -> 0.64; mean absolute error
# 0.7 cm (its worst object 1.2 cm) -> at most 1.2 cm.
expectations:
  - variant: lysenkov2012
    metric: success_rate
    per: object
    at_least: 0.9
  - variant: lysenkov2012
    metric: mean_abs_translation_error_m
    at_most: 0.012
  - variant: lysenkov2012
    metric: recognition_rate
    at_least: 0.64
  - variant: lysenkov2012-glassbench
    metric: success_rate
    per: object
    at_least: 0.9
  - variant: lysenkov2012-glassbench
    metric: mean_abs_translation_error_m
    at_most: 0.012
  - variant: lysenkov2012-glassbench
    metric: recognition_rate
    at_least: 0.64
