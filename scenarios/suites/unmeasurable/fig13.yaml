# papers/003 Fig. 13 analog (specs/003.md section 5): one object at the centre of a circular track
# on a 3 x 3 m floor, no wall; a depth-only Kinect v1 1.0 m from (0, 0, 0.1) at 25 deg elevation
# captures 12 views every 30 deg; unmeasurable_area/multiview fuses them into the occupancy grid of
# eq. 2 (written to OUT/occupancy/LABEL/SCENE.ply and .json) and the report scores it against the
# ground-truth solid (IoU after 1, 2, 3, 4, 6, 12 views, centroid error in the table plane). The
# paper shows the plastic bottle; the cube and the labelled bottle are there for the revision rule.
suite: unmeasurable/fig13
description: >
  papers/003 Fig. 13: 12 orbit views of plastic_bottle (and of wooden_cube, labelled_bottle), the
  multi-view occupancy grid against the solid.
seed: 2013

sensor: {preset: kinect_v1, rgb: false}

scenes:
  - name: orbit
    for_each_object: [plastic_bottle, labelled_bottle, wooden_cube]
    frames: 12
    table: {size: [3.0, 3.0], texture: uniform, color: [0.6, 0.6, 0.6], ir_albedo: 0.6}
    placement: {region: [[0, 0], [0, 0]], yaw: 0}
    camera: {path: orbit, target: [0, 0, 0.1], start_azimuth_deg: 0, azimuth_step_deg: 30,
             elevation_deg: 25, distance: 1.0}

variants:
  - name: unmeasurable_area/multiview
    label: unmeasurable-area-multiview
    options: {analytic_table: true, occupancy_dir: "{occupancy}"}

reports:
  title: papers/003 Fig. 13 analog (multi-view occupancy)
  formats: [md, json, html]
  overlays: 0

# No expectations: a measurement (the grid is scored in the report).
