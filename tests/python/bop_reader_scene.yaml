# The dataset tests/python/bop_reader.py reads: a test scene of an opaque box and a glass on a
# table (no wall: every measured pixel outside the objects is the table plane z = 0) and a train
# split of 2 elevations x 3 azimuths per object, small images.
name: bop_reader
objects: [milk_box_2, glass]
frames: 3
seed: 11
sensor: {preset: kinect_v1, resolution: [160, 120]}
placement: {region: [[-0.1, -0.08], [0.1, 0.08]]}
train: {elevation_deg: [25, 50], azimuths: 3, distance: 0.95}
