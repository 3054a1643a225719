# scenarios/scenes/kinect_glasses.yaml in a room (issue 20, acquisition realism): the same desk,
# glasses and viewpoints, with a floor 0.75 m below the desk top, walls and furniture at an
# office's distances, and dark and shiny opaque objects on the desk near the glasses, as on the
# real WG frame (../shared/data/real/wg_transparent_objects_kinect_sample: a cluttered desk with a
# monitor and a wall behind it). docs/realism.md compares the two scenes' whole-frame statistics
# with the real frame's.
name: kinect_glasses_room
objects: [glass, middle_cup]
frames: 4
seed: 7
# The desk's printed and dark things (sheets of printed paper, keyboards: texture desk), as the real
# desk's legal pad and keyboard, where most of its Canny edges are.
table: {size: [1.6, 1.2], texture: desk, color: [0.45, 0.20, 0.15]}
background: {wall: true, distance: 0.6, texture: uniform, color: [0.7, 0.7, 0.68]}
lighting: {preset: office}
placement: {pose: upright, region: [[-0.06, -0.05], [0.06, 0.05]], yaw: random}
camera: {distance: [0.82, 0.9], elevation_deg: [50, 60], azimuth_deg: [-20, 20], look_at_jitter: 0.01}
sensor: {preset: kinect_v1}
room: {table_height_m: 0.75, walls_m: [2.0, 2.0, 3.5, 1.0], height_m: 2.6, furniture: 4}
clutter: {count: [3, 5], kinds: [dark_mug, metal_can, black_box], radius_m: [0.12, 0.35]}
