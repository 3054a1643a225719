# papers/004's design choices switched off one at a time (and one improvement, and an ORACLE bound)
# on the scenes of scenarios/suites/teng/table1.yaml (the same 15 clutters, seeds, frames and train
# split, so the database is the same content and its cache is shared). docs/reproductions/teng.md has
# the tables.
suite: teng/ablations
description: >
  teng_surface and its variants (one signature half, SIFT for ASIFT, no ICP, no fitness gate, one
  instance per object, the 3 nearest training segments, ORACLE segments) on the fifteen clutters of
  teng/table1.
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
  - name: teng_surface/hsv-only
    options: {database_cache_dir: "{cache}"}
  - name: teng_surface/asift-only
    options: {database_cache_dir: "{cache}"}
  - name: teng_surface/sift
    options: {database_cache_dir: "{cache}"}
  - name: teng_surface/no-icp
    options: {database_cache_dir: "{cache}"}
  - name: teng_surface/no-fitness-gate
    options: {database_cache_dir: "{cache}"}
  - name: teng_surface/single-instance
    options: {database_cache_dir: "{cache}"}
  - name: teng_surface/top3
    options: {database_cache_dir: "{cache}"}
  - name: teng_surface/oracle-segments
    options: {database_cache_dir: "{cache}"}

reports:
  title: papers/004 ablations (teng_surface variants in clutter)
  references: [papers/004/table1]
  formats: [md, json, html]
  sections: [overview, bop, teng, timing]
  overlays: 0

expectations:
  - variant: teng-surface
    metric: adds_accuracy
    at_least: 0.3
