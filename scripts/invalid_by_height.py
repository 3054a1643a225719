#!/usr/bin/python3
"""The sensor's missing depth on an object, by height above the object's base: which parts of it a
depth-based segmentation can see.

Usage: scripts/invalid_by_height.py SCENE_DIR EDGE_MM [EDGE_MM ...] [--segments DIR]

SCENE_DIR is a rendered BOP scene folder (test/000005: scene_gt.json, scene_camera.json, mask_visib/,
depth/, depth_gt/); the edges cut the object's height (its model frame's z, mm, the base at 0) into bands,
e.g. `0 12 100 200` for a wine glass's foot, stem and bowl. Every pixel of the object's visible mask goes
to the band of its surface point's height (from the ideal depth, depth_gt/); the band's share of pixels
without sensor depth (depth/ = 0) is printed as a Markdown table, over every image of the scene that holds
exactly one object. With --segments DIR (a method's segmentation per image, DIR/SSSSSS_IIIIII_glass.png,
non-zero inside: what tools/transparent_objects/bop_driver --debug-dir writes) also, per image, the share
of each band's pixels inside the segment. Needs Debian's python3-numpy and python3-opencv.
"""
import json
import os
import sys

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")
import cv2  # noqa: E402
import numpy as np  # noqa: E402


def main():
    args = sys.argv[1:]
    segments = None
    if "--segments" in args:
        i = args.index("--segments")
        if i + 1 >= len(args):
            sys.exit("--segments: expected a folder")
        segments = args[i + 1]
        del args[i:i + 2]
    if len(args) < 3:
        sys.exit(__doc__)
    scene = args[0]
    edges = [float(e) for e in args[1:]]
    if any(b <= a for a, b in zip(edges, edges[1:])):
        sys.exit(f"band edges must increase: {edges}")
    gt = json.load(open(f"{scene}/scene_gt.json", encoding="utf-8"))
    cameras = json.load(open(f"{scene}/scene_camera.json", encoding="utf-8"))
    missing = np.zeros(len(edges) - 1)
    total = np.zeros(len(edges) - 1)
    images = 0
    scene_id = int(os.path.basename(os.path.normpath(scene)))
    segment_rows = []
    for key in sorted(gt, key=int):
        if len(gt[key]) != 1:
            continue
        images += 1
        im = int(key)
        K = np.array(cameras[key]["cam_K"]).reshape(3, 3)
        R = np.array(gt[key][0]["cam_R_m2c"]).reshape(3, 3)
        t = np.array(gt[key][0]["cam_t_m2c"])
        mask = cv2.imread(f"{scene}/mask_visib/{im:06d}_000000.png", cv2.IMREAD_GRAYSCALE) > 0
        ideal = cv2.imread(f"{scene}/depth_gt/{im:06d}.exr", cv2.IMREAD_UNCHANGED)
        depth = cv2.imread(f"{scene}/depth/{im:06d}.png", cv2.IMREAD_UNCHANGED)
        if mask is None or ideal is None or depth is None:
            sys.exit(f"{scene}: image {im:06d}: mask_visib, depth_gt or depth missing")
        if ideal.ndim == 3:
            ideal = ideal[:, :, 0]
        v, u = np.nonzero(mask)
        z_mm = ideal[v, u].astype(float) * 1000.0  # depth_gt is metres
        rays = np.linalg.inv(K) @ np.stack([u, v, np.ones_like(u)]).astype(float)
        height = (R.T @ (rays * z_mm - t[:, None]))[2]
        band = np.digitize(height, edges) - 1
        inside = (band >= 0) & (band < len(edges) - 1) & np.isfinite(z_mm)
        np.add.at(total, band[inside], 1)
        np.add.at(missing, band[inside & (depth[v, u] == 0)], 1)
        if segments is not None:
            path = os.path.join(segments, f"{scene_id:06d}_{im:06d}_glass.png")
            if not os.path.isfile(path):
                continue  # the method ran on some images only
            segment = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
            in_segment = segment[v, u] > 0
            row = []
            for b in range(len(edges) - 1):
                n = np.count_nonzero(inside & (band == b))
                row.append(np.count_nonzero(inside & (band == b) & in_segment) / n if n else float("nan"))
            segment_rows.append((im, row))
    print(f"| height above the base (mm) | pixels ({images} images) | without depth |")
    print("| --- | ---: | ---: |")
    for i in range(len(edges) - 1):
        share = missing[i] / total[i] if total[i] else float("nan")
        print(f"| {edges[i]:g}-{edges[i + 1]:g} | {int(total[i])} | {100 * share:.1f} % |")
    if segments is not None:
        print()
        print("| image | " + " | ".join(f"{a:g}-{b:g} mm in the segment" for a, b in zip(edges, edges[1:])) + " |")
        print("| ---: |" + " ---: |" * (len(edges) - 1))
        for im, row in segment_rows:
            print(f"| {im} | " + " | ".join(f"{100 * r:.0f} %" for r in row) + " |")


if __name__ == "__main__":
    main()
