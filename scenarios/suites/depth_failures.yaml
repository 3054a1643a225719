# What lysenkov2012 owes to each way the simulated Kinect fails on glass: the five objects of
# papers/000 section VI-A, one at a time, from the same viewpoints (every entry has the same seed),
# with the sensor as it is, with one failure rule of depth model A switched off per entry
# (docs/simulator.md, "Depth sensor options on glass"), and with an explicit oracle sensor that reads
# the true depth everywhere. The method segments glass where the depth is missing, so it leans on
# the failures; this suite measures how much. The entries share the
# first one's table, background, lighting, placement and camera (YAML anchors and aliases).
suite: depth_failures
description: >
  Five transparent objects, one at a time, six Kinect v1 viewpoints each, under five versions of
  the depth-failure model (all rules; no noise; no scattering spots; no glints or highlight
  returns; the pattern seen through glass never lost to window warp or two layers) and an oracle
  sensor that reads the true depth (no failures at all); lysenkov2012.
seed: 2012

sensor: {preset: kinect_v1}
render: {samples_per_pixel: 2}

scenes:
  - name: all
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 6
    seed: 2012
    factors: {failures: all}
    table: &table {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
    background: &background {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: &lighting {preset: office}
    placement: &placement {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
    camera: &camera {distance: [0.85, 1.15], elevation_deg: [30, 60], azimuth_deg: [-60, 60], look_at_jitter: 0.02}
  - name: no-noise
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 6
    seed: 2012
    factors: {failures: no-noise}
    sensor: {noise: false}
    table: *table
    background: *background
    lighting: *lighting
    placement: *placement
    camera: *camera
  - name: no-spots
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 6
    seed: 2012
    factors: {failures: no-spots}
    sensor: {scatter_coverage: 0}
    table: *table
    background: *background
    lighting: *lighting
    placement: *placement
    camera: *camera
  - name: no-glints
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 6
    seed: 2012
    factors: {failures: no-glints}
    sensor: {glint_cos: 1, surface_return_cos: 1}
    table: *table
    background: *background
    lighting: *lighting
    placement: *placement
    camera: *camera
  - name: pattern-kept
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 6
    seed: 2012
    factors: {failures: pattern-kept}
    sensor: {max_window_warp_px: 1000, max_layer_gap_px: 1000}
    table: *table
    background: *background
    lighting: *lighting
    placement: *placement
    camera: *camera
  - name: oracle-depth              # an explicit oracle: the true depth everywhere, glass included
    for_each_object: [bank, bottle, bucket, glass, wine_glass]
    frames: 6
    seed: 2012
    factors: {failures: oracle-depth}
    sensor: {ideal_depth: true}
    table: *table
    background: *background
    lighting: *lighting
    placement: *placement
    camera: *camera

variants:
  - lysenkov2012

reports:
  title: lysenkov2012 under five versions of the simulated Kinect's failures on glass
  formats: [md, json, html]
  overlays: 0
  sections: [overview, pose_accuracy, factors, timing]

expectations:
  # Measured (session 13, the paper's method): 6 of 6 per object under each failure model, the wine
  # glass 5 of 6 (one viewpoint taken for the glass under all five); 0 of 30 with the oracle sensor
  # (docs/suites.md). Per object and failure model 5 of 6 passes (0.83).
  - variant: lysenkov2012
    metric: success_rate
    per: object
    where: {failures: all}
    at_least: 0.8
  - variant: lysenkov2012
    metric: success_rate
    per: object
    where: {failures: no-noise}
    at_least: 0.8
  - variant: lysenkov2012
    metric: success_rate
    per: object
    where: {failures: no-spots}
    at_least: 0.8
  - variant: lysenkov2012
    metric: success_rate
    per: object
    where: {failures: no-glints}
    at_least: 0.8
  - variant: lysenkov2012
    metric: success_rate
    per: object
    where: {failures: pattern-kept}
    at_least: 0.8
  - variant: lysenkov2012          # the finding: the method lives on the sensor's failures
    metric: success_rate
    where: {failures: oracle-depth}
    at_most: 0.1
