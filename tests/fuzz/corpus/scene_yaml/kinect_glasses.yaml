# A glass tumbler and a cup on a desk seen by a Kinect v1 from about 0.85 m, looking down at about
# 55 deg, like the real frame of ../shared/data/real/wg_transparent_objects_kinect_sample
# (papers/000's setting): there the table plane seen in depth.xml.gz tilts by about 57 deg to the
# optical axis, the glass and the cup stand about 6 cm apart at 0.83-0.87 m, and the monitor and
# wall behind the desk are more than half a metre behind them.
name: kinect_glasses
objects: [glass, middle_cup]
frames: 4
seed: 7
table: {size: [1.6, 1.2], texture: wood, color: [0.45, 0.20, 0.15]}
background: {wall: true, distance: 0.6, texture: uniform, color: [0.7, 0.7, 0.68]}
lighting: {preset: office}
placement: {pose: upright, region: [[-0.06, -0.05], [0.06, 0.05]], yaw: random}
camera: {distance: [0.82, 0.9], elevation_deg: [50, 60], azimuth_deg: [-20, 20], look_at_jitter: 0.01}
sensor: {preset: kinect_v1}
