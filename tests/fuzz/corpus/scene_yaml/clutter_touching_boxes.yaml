# papers/004's clutter (specs/004.md section 2): 3-6 printed boxes of the library on a table, repeats
# allowed, standing or lying, touching each other so that they occlude one another, seen by a Kinect v1
# from 0.85-1.15 m at 20-45 deg elevation. Three or four distinct boxes, then up to two more of the four
# (a second cereal box, say); each box after the first slides toward the nearest one placed before it
# until their footprints touch (placement.contact). The objects are opaque: touching is allowed (glass
# would need a gap, docs/simulator.md). Each frame draws a new clutter (per_frame), as the paper's 15
# images show 15 arrangements. The train split holds 24 views of each box alone (3 elevations x 8
# azimuths, the paper's training set), what teng_surface builds its database from.
name: clutter_touching_boxes
objects:
  - {choose: [cereal_box, cup_noodle, milk_box_1, milk_box_2], count: [3, 4]}
  - {choose: [cereal_box, cup_noodle, milk_box_1, milk_box_2], count: [0, 2]}
frames: 4
seed: 2013
table: {size: [1.2, 0.8], texture: wood, color: [0.55, 0.40, 0.25]}
background: {wall: true, distance: 0.45, texture: uniform, color: [0.75, 0.75, 0.72]}
lighting: {preset: office}
placement:
  pose: mixed
  lying_probability: 0.4
  region: [[-0.2, -0.15], [0.2, 0.15]]
  yaw: random
  footprint: hull
  min_gap: 0
  contact: true
  per_frame: true
camera: {distance: [0.85, 1.15], elevation_deg: [20, 45], azimuth_deg: [-60, 60], look_at_jitter: 0.02}
sensor: {preset: kinect_v1}
train: {elevation_deg: [20, 40, 60], azimuths: 8, distance: 0.9}
