#!/usr/bin/env python3
"""An independent numpy computation of the depth-completion metrics `glassbench inspect --json` prints
(ClearGrasp's and TransCG's RMSE, MAE, REL, delta < 1.05 / 1.10 / 1.25, and the missing fraction) over
the transparent pixels with ground-truth depth of an imported real dataset: depth/ (16-bit PNG at
camera.json's depth_scale, mm), depth_gt/ (EXR, metres), material/ (1 = transparent).

Usage: depth_metrics.py DATASET INSPECT.json; exit 1 on a mismatch beyond 1e-6.
"""
import json
import os
import sys

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")
import cv2  # noqa: E402
import numpy as np  # noqa: E402


def metrics(depth, truth, transparent):
    counted = transparent & (truth > 0)
    pixels = int(counted.sum())
    has = counted & (depth > 0)
    d, t = depth[has].astype(np.float64), truth[has].astype(np.float64)
    err = np.abs(d - t)
    ratio = np.maximum(d / t, t / d)
    return pixels, {
        "missing": 1.0 - has.sum() / pixels,
        "rmse_m": float(np.sqrt(np.mean(err ** 2))),
        "mae_m": float(np.mean(err)),
        "rel": float(np.mean(err / t)),
        "delta_105": float(np.mean(ratio < 1.05)),
        "delta_110": float(np.mean(ratio < 1.10)),
        "delta_125": float(np.mean(ratio < 1.25)),
    }


def main():
    root, inspect_json = sys.argv[1], sys.argv[2]
    scale = json.load(open(os.path.join(root, "camera.json")))["depth_scale"]
    summary = json.load(open(inspect_json))
    checked, bad = 0, 0
    for scene in summary["scenes"]:
        folder = os.path.join(root, "test", "%06d" % scene["scene_id"])
        for image in scene["image_summaries"]:
            name = "%06d" % image["im_id"]
            raw = cv2.imread(os.path.join(folder, "depth", name + ".png"), cv2.IMREAD_UNCHANGED)
            depth = raw.astype(np.float32) * np.float32(scale) / np.float32(1000.0)
            truth = cv2.imread(os.path.join(folder, "depth_gt", name + ".exr"), cv2.IMREAD_UNCHANGED)
            material = cv2.imread(os.path.join(folder, "material", name + ".png"), cv2.IMREAD_UNCHANGED)
            if truth.ndim == 3:
                truth = truth[:, :, 0]
            pixels, ours = metrics(depth, truth, material == 1)
            theirs = image["transparent_depth"]
            if pixels != theirs["pixels"]:
                print("image %s: %d pixels, inspect %d" % (name, pixels, theirs["pixels"]))
                bad += 1
            expected = dict(theirs["completion"], missing=theirs["missing"])
            for key, value in ours.items():
                if abs(value - expected[key]) > 1e-6:
                    print("image %s: %s numpy %.9f, inspect %.9f" % (name, key, value, expected[key]))
                    bad += 1
            checked += 1
    print("%d images, %d mismatches" % (checked, bad))
    return 1 if bad or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
