# The scene of the path-traced check (docs/pathtrace.md, scripts/pathtrace_check.py): a wine glass,
# a bottle and a tumbler on a wooden table before a painting, lit by the office preset (a ceiling
# panel and a point light, whose hard shadows fall toward the camera), seen from the side the
# shadows fall to, at 320x240 so that Cycles renders it on two cores in minutes.
name: pathtrace_check
objects: [wine_glass, bottle, glass]
frames: 1
seed: 21
table: {size: [1.2, 0.8], texture: wood, color: [0.55, 0.38, 0.20]}
background: {wall: true, distance: 0.35, texture: painting, color: [0.5, 0.45, 0.4], feature_size: 0.08}
lighting: {preset: office}
placement: {pose: upright, region: [[-0.12, -0.06], [0.12, 0.06]], yaw: 0, min_gap: 0.02}
camera: {distance: [0.75, 0.75], elevation_deg: [35, 35], azimuth_deg: [-60, -60], look_at_jitter: 0}
sensor: {preset: kinect_v1, resolution: [320, 240]}
