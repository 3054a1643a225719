#!/usr/bin/env python3
"""The real WG Kinect frame's view and desk, measured from its own depth (issue 20).

Fits the desk plane to the frame's depth (RANSAC, 6 mm, then least squares over the inliers), finds
the desk's near edge and back edge (the lowest and highest rows of plane pixels in columns the
objects leave free), and writes the camera and the named points below in the table frame of
`scenarios/scenes/kinect_wg_desk.yaml`: z up from the desk top, x along the near edge, y toward the
wall, the origin at the desk's centre for a desk of --width metres whose left end is at the side
wall. The points are pixels of image.png (by hand: the middle of each thing's footprint) carried
along the camera ray to the height of the surface marked and dropped to the desk (a raised surface
seen from above lies nearer the camera than the desk point behind it). For orientation,
the glasses' places are the README's (the authors' implementation's estimate, not ground truth).

Needs OpenCV's Python bindings (Debian's python3-opencv: /usr/bin/python3).

    /usr/bin/python3 scripts/wg_desk_view.py ../shared/data/real/wg_transparent_objects_kinect_sample
"""

import argparse
import sys

import cv2
import numpy as np

FX = FY = 525.0
CX, CY = 320.5, 240.5

# name: (u, v, height of the surface marked, m); by hand on image.png.
POINTS = {
    "keyboard": (478, 275, 0.015),
    "monitor foot": (465, 80, 0.0),
    "power strip": (155, 78, 0.04),
    "plastic cup (base)": (158, 232, 0.0),
    "bowl": (230, 180, 0.0),
    "foam cube": (68, 262, 0.05),
    "legal pad": (230, 333, 0.0),
    "phone": (232, 333, 0.006),
    "mouse": (605, 165, 0.03),
    "side wall": (20, 140, 0.0),
}
GLASSES = {"tall_glass (glass)": (0.007, -0.064, 0.869), "cup (middle_cup)": (-0.030, 0.007, 0.829)}


def fit_plane(points, rng):
    best = None
    for _ in range(3000):
        s = points[rng.choice(len(points), 3, replace=False)]
        n = np.cross(s[1] - s[0], s[2] - s[0])
        if np.linalg.norm(n) < 1e-9:
            continue
        n /= np.linalg.norm(n)
        inliers = np.abs(points @ n - n @ s[0]) < 0.006
        if best is None or inliers.sum() > best.sum():
            best = inliers
    q = points[best]
    c = q.mean(0)
    n = np.linalg.svd(q - c, full_matrices=False)[2][2]
    d = -n @ c
    if d < 0:  # the normal toward the camera: the camera at height d
        n, d = -n, -d
    return n, d, best


def line_direction(points):
    c = points.mean(0)
    return c, np.linalg.svd(points - c, full_matrices=False)[2][0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sample", help="the wg_transparent_objects_kinect_sample folder")
    parser.add_argument("--width", type=float, default=1.5, help="the desk's width, m (1.5)")
    args = parser.parse_args()
    fs = cv2.FileStorage(args.sample + "/depth.xml.gz", cv2.FILE_STORAGE_READ)
    depth = fs.getNode("depth_image").mat()
    if depth is None or depth.shape != (480, 640):
        sys.exit(f"{args.sample}/depth.xml.gz: expected a 480x640 depth_image")
    v, u = np.mgrid[0:480, 0:640]
    ok = np.isfinite(depth)
    pts = np.stack([((u - CX) * depth / FX)[ok], ((v - CY) * depth / FY)[ok], depth[ok]], 1)
    n, d, inliers = fit_plane(pts, np.random.default_rng(0))
    plane = np.zeros((480, 640), np.uint8)
    plane.ravel()[np.flatnonzero(ok.ravel())[inliers]] = 1
    plane = cv2.morphologyEx(plane, cv2.MORPH_CLOSE, np.ones((9, 9), np.uint8)) > 0

    def on_desk(px, py, height=0.0):
        ray = np.array([(px - CX) / FX, (py - CY) / FY, 1.0])
        return ray * ((height - d) / (n @ ray))  # where the ray is `height` over the desk

    # The near edge: the lowest plane pixel of each column the pad (which overhangs it) leaves free;
    # the back edge: the highest, left of the monitor.
    near = np.array([on_desk(c, np.flatnonzero(plane[:, c]).max() + 0.5)
                     for c in list(range(15, 170, 5)) + list(range(360, 600, 5))])
    back = np.array([on_desk(c, np.flatnonzero(plane[:, c]).min() - 0.5) for c in range(50, 220, 5)])
    origin, x = line_direction(near)
    x -= (x @ n) * n
    x /= np.linalg.norm(x)
    if x[0] < 0:
        x = -x
    y = np.cross(n, x)
    back_c, _ = line_direction(back)
    desk_depth = (back_c - origin) @ y
    r = np.stack([x, y, n])  # table from camera, rotation
    side = r @ (on_desk(*POINTS["side wall"][:2]) - origin)
    centre = np.array([side[0] + 0.5 * args.width, 0.5 * desk_depth, 0.0])

    def table(p_cam):
        return r @ (p_cam - origin) - centre

    print(f"desk plane: normal {np.round(n, 4).tolist()} (camera frame), camera {d:.3f} m above it, "
          f"{inliers.sum()} of {len(pts)} valid pixels within 6 mm")
    print(f"optical axis {np.degrees(np.arcsin(abs(n[2]))):.1f} deg below the desk plane; "
          f"desk {desk_depth:.3f} m deep (near edge to the back wall), side wall at x "
          f"{side[0]:.3f} from the near edge's mid column")
    eye = table(np.zeros(3))
    axis = r @ np.array([0.0, 0.0, 1.0])
    target = eye + axis * (eye[2] / -axis[2])
    up = r @ np.array([0.0, -1.0, 0.0])
    fmt = lambda a: "[" + ", ".join(f"{c:.4f}" for c in a) + "]"
    print(f"table: size [{args.width}, {desk_depth:.3f}]; background distance {0.5 * desk_depth:.4f}")
    print(f"camera: {{path: fixed, eye: {fmt(eye)}, target: {fmt(target)}, up: {fmt(up)}}}")
    for name, t in GLASSES.items():
        print(f"{name}: at {fmt(table(np.array(t))[:2])}")
    for name, (pu, pv, h) in POINTS.items():
        p = table(on_desk(pu, pv, h))
        print(f"{name}: at {fmt(p[:2])} (pixel {pu}, {pv}; surface {h * 1000:.0f} mm high)")


if __name__ == "__main__":
    main()
