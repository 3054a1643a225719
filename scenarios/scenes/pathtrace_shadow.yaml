# The point-light variant of pathtrace_check.yaml (docs/pathtrace.md): the same objects, table,
# wall and camera under the `point` preset alone, so that the shadows of the glass (bias (a) of
# issue 21: how much of a point light passes a glass) are lit by nothing but that light, the
# ambient term and, in Cycles, the caustics and one bounce of indirect light.
name: pathtrace_shadow
objects: [wine_glass, bottle, glass]
frames: 1
seed: 21
table: {size: [1.2, 0.8], texture: wood, color: [0.55, 0.38, 0.20]}
background: {wall: true, distance: 0.35, texture: painting, color: [0.5, 0.45, 0.4], feature_size: 0.08}
lighting: {preset: point}
placement: {pose: upright, region: [[-0.12, -0.06], [0.12, 0.06]], yaw: 0, min_gap: 0.02}
camera: {distance: [0.75, 0.75], elevation_deg: [35, 35], azimuth_deg: [-60, -60], look_at_jitter: 0}
sensor: {preset: kinect_v1, resolution: [320, 240]}
