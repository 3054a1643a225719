# papers/004 Table I (Teng & Xiao 2014, section IV): 15 cluttered scenes of 3-6 of the four printed
# objects (cereal box, cup noodle, milk box 1, milk box 2; repeats allowed: three or four distinct
# boxes, then up to two more copies), standing or lying, each box after the first slid against the
# nearest one placed before it (placement.contact) so that they occlude one another; a Kinect v1
# within about 1 m (0.85-1.15 m: it measures from 0.8 m), 20-45 deg elevation, 4 frames per scene
# (60 images; the paper: 15). The train split holds 24 views of each box alone (3 elevations x 8
# azimuths), the paper's 24 images per object; the methods that learn from views (teng_surface,
# linemod) read it. Scene seeds 2014-2028. docs/reproductions/teng.md has the tables (made by
# scripts/reproduction_doc.py from this suite's run).
suite: teng/table1
description: >
  Fifteen clutters of 3-6 printed boxes touching each other (repeats allowed), four Kinect v1
  frames each; teng_surface (papers/004) beside lysenkov2012, depth_icp, ppf and linemod.
seed: 2014

sensor: {preset: kinect_v1}
render: {samples_per_pixel: 2}
train: {elevation_deg: [20, 40, 60], azimuths: 8, distance: 0.9}

scenes:
  - name: clutter01
    seed: 2014
    objects: &objects
      - {choose: [cereal_box, cup_noodle, milk_box_1, milk_box_2], count: [3, 4]}
      - {choose: [cereal_box, cup_noodle, milk_box_1, milk_box_2], count: [0, 2]}
    frames: 4
    table: &table {size: [1.2, 0.8], texture: wood, color: [0.55, 0.40, 0.25]}
    background: &background {wall: true, distance: 0.45, texture: uniform, color: [0.75, 0.75, 0.72]}
    lighting: &lighting {preset: office}
    placement: &placement
      pose: mixed
      lying_probability: 0.4
      region: [[-0.2, -0.15], [0.2, 0.15]]
      yaw: random
      footprint: hull
      min_gap: 0
      contact: true
    camera: &camera {distance: [0.85, 1.15], elevation_deg: [20, 45], azimuth_deg: [-60, 60], look_at_jitter: 0.02}
  - {name: clutter02, seed: 2015, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter03, seed: 2016, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter04, seed: 2017, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter05, seed: 2018, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter06, seed: 2019, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter07, seed: 2020, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter08, seed: 2021, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter09, seed: 2022, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter10, seed: 2023, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter11, seed: 2024, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter12, seed: 2025, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter13, seed: 2026, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter14, seed: 2027, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}
  - {name: clutter15, seed: 2028, objects: *objects, frames: 4, table: *table, background: *background, lighting: *lighting, placement: *placement, camera: *camera}

variants:
  - name: teng_surface
    options: {database_cache_dir: "{cache}"}
  - lysenkov2012
  - depth_icp
  - ppf
  - linemod

reports:
  title: papers/004 Table I reproduced (detection and pose estimation in clutter)
  references: [papers/004/table1]
  formats: [md, json, html]
  sections: [overview, bop, detection, teng, adds, timing]
  overlays: 4

expectations:
  # The paper: 45 of 53 instances with a correct pose (0.85).
  - variant: teng-surface
    metric: adds_accuracy
    at_least: 0.3
