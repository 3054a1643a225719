# papers/003's rig (specs/003.md section 5): a Kinect v1 fixed at (0, -0.50, 0.30) m looking at
# (0, 0.83, 0.10), independent of the objects, over a field of 3 x 3 cells of 420 mm (centres
# x in {-0.42, 0, 0.42}, y in {0.41, 0.83, 1.25}); one object at a cell centre with yaw 0 and the
# board (the wall) 0.20 m behind it. This file is the centre cell; the other cells move
# placement.region to their centre and background.distance to y_cell + 0.20 (a suite sweeps
# them). Every frame is the same view with a new noise realisation (papers/003 averages 150). The
# method reads depth only: a depth-only sensor renders no RGB (about 3.5x faster a frame).
name: paper003_fixed_kinect
objects: [labelled_bottle]
frames: 4
seed: 2003
table: {size: [4.0, 4.0], texture: uniform, color: [0.6, 0.6, 0.6], ir_albedo: 0.6}
background: {wall: true, distance: 1.03, height: 0.5, width: 4.0, texture: uniform}
placement: {region: [[0, 0.83], [0, 0.83]], yaw: 0}
camera: {path: fixed, eye: [0, -0.5, 0.3], target: [0, 0.83, 0.1]}
sensor: {preset: kinect_v1, rgb: false}
