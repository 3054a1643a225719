# papers/000 section VI-A (Fig. 7-9): one transparent object (glass) on a table with a uniform
# background, seen by a Kinect v1 from viewpoints over the table (the paper's 70-120 images per
# object; the object stays, the camera moves, so the relative error of Fig. 8 is defined).
# The Kinect v1 measures from 0.8 m, so the camera stands 0.85-1.15 m from the object. The table
# stands against the wall (its far edge at the wall), as a desk does.
name: lysenkov2012_pose_glass
objects: [glass]
frames: 100
seed: 2015
table: {size: [1.4, 1.0], texture: uniform, color: [0.62, 0.60, 0.56]}
background: {wall: true, distance: 0.5, texture: uniform, color: [0.75, 0.75, 0.72]}
lighting: {preset: office}
placement: {pose: upright, region: [[-0.05, -0.05], [0.05, 0.05]], yaw: random}
camera: {distance: [0.85, 1.15], elevation_deg: [30, 60], azimuth_deg: [-60, 60], look_at_jitter: 0.02}
sensor: {preset: kinect_v1}
