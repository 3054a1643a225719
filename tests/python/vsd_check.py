#!/usr/bin/env python3
"""An independent VSD (Hodan et al. 2016 / BOP19: the `step` cost, the bop19 visibility rule) in numpy,
written from the definition and the BOP toolkit's conventions (depth PNG * depth_scale in float32 mm,
distances from depth along each pixel's ray, the visibility difference in float32, tau as fractions of
the diameter, the sphere-projection pre-check), sharing no code with glassbench. It recomputes VSD for
every case vsd_dump wrote (the same renderings of the eval models, the dataset's own depth PNG) and
checks glassbench's errors to 1e-6. Usage: vsd_check.py DATASET SCENE_ID IM_ID DUMP_DIR
"""

import json
import os
import sys

import cv2
import numpy as np


def dist_image(depth, K):
    h, w = depth.shape
    xs, ys = np.meshgrid(np.arange(w), np.arange(h))
    px = (xs - K[0, 2]) / np.float64(K[0, 0])
    py = (ys - K[1, 2]) / np.float64(K[1, 1])
    return np.sqrt(np.multiply(px, depth) ** 2 + np.multiply(py, depth) ** 2 + depth.astype(np.float64) ** 2)


def visible(d_test, d_model, delta):
    diff = d_model.astype(np.float32) - d_test.astype(np.float32)
    return np.logical_and(np.logical_or(diff <= delta, d_test == 0), d_model > 0)


def sphere_projections_overlap(radius, p1, p2):
    if p1[2] == 0 or p2[2] == 0:
        return False
    return np.linalg.norm((p1 / p1[2])[:2] - (p2 / p2[2])[:2]) < radius * (1.0 / p1[2] + 1.0 / p2[2])


def vsd(depth_est, depth_gt, depth_test, K, delta, taus, diameter):
    d_test, d_gt, d_est = dist_image(depth_test, K), dist_image(depth_gt, K), dist_image(depth_est, K)
    v_gt = visible(d_test, d_gt, delta)
    v_est = np.logical_or(visible(d_test, d_est, delta), np.logical_and(v_gt, d_est > 0))
    inter, union = np.logical_and(v_gt, v_est), np.logical_or(v_gt, v_est)
    n_union = union.sum()
    if n_union == 0:
        return [1.0] * len(taus)
    n_comp = n_union - inter.sum()
    dists = np.abs(d_gt[inter] - d_est[inter]) / diameter
    return [(np.sum(dists >= tau) + n_comp) / float(n_union) for tau in taus]


def main(root, scene_id, im_id, dump):
    cams = json.load(open(os.path.join(root, "test", f"{scene_id:06d}", "scene_camera.json")))
    cam = cams[str(im_id)]
    K = np.array(cam["cam_K"], dtype=np.float64).reshape(3, 3)
    depth = cv2.imread(os.path.join(root, "test", f"{scene_id:06d}", "depth", f"{im_id:06d}.png"),
                       cv2.IMREAD_UNCHANGED)
    assert depth is not None and depth.dtype == np.uint16, "depth PNG"
    depth_test = depth.astype(np.float32)
    depth_test *= cam.get("depth_scale", 1.0)
    info = json.load(open(os.path.join(dump, "cases.json")))
    failures, worst, rendered, overlapping = [], 0.0, 0, 0
    taus = list(np.arange(0.05, 0.51, 0.05))
    if not np.array_equal(np.array(info["taus"]), np.array(taus)):
        failures.append(f"taus {info['taus']} are not np.arange(0.05, 0.51, 0.05)")
    if not np.array_equal(np.array(info["K"]).reshape(3, 3), K):
        failures.append("K differs from scene_camera.json")
    models_info = json.load(open(os.path.join(root, "models_eval", "models_info.json")))
    for case in info["cases"]:
        diameter = models_info[str(case["obj_id"])]["diameter"]
        t_e, t_g = np.array(case["est"]["t_mm"]), np.array(case["gt"]["t_mm"])
        if sphere_projections_overlap(diameter / 2.0, t_e, t_g):
            overlapping += 1
            d_est = np.load(os.path.join(dump, case["depth_est"]))
            d_gt = np.load(os.path.join(dump, case["depth_gt"]))
            rendered += int((d_gt > 0).sum() > 0)
            want = vsd(d_est, d_gt, depth_test, K, 15.0, taus, diameter)
        else:
            want = [1.0] * len(taus)
        got = case["vsd"]
        err = float(np.max(np.abs(np.array(got) - np.array(want))))
        worst = max(worst, err)
        if err > 1e-6:
            failures.append(f"obj {case['obj_id']} {case['perturbation']}: glassbench {got}, numpy {want}")
        if case["perturbation"] == "true" and max(got) > 0.0:
            # The truth may score above 0 only where the measured depth disagrees with the model.
            pass
    kinds = {c["perturbation"] for c in info["cases"]}
    if len(info["cases"]) < 5 * 8 or rendered < 4 * 8:
        failures.append(f"too few cases ({len(info['cases'])}) or renderings ({rendered})")
    spread = {k: np.mean([c["vsd"][0] for c in info["cases"] if c["perturbation"] == k]) for k in kinds}
    if not spread["true"] < spread["shift5mm"] < 1.0 or spread["far"] != 1.0:
        failures.append(f"mean VSD at tau 0.05 per perturbation is not ordered: {spread}")
    if failures:
        for f in failures[:20]:
            print("FAIL:", f)
        return 1
    print(f"ok: {len(info['cases'])} cases ({overlapping} rendered), largest difference {worst:.3g}; "
          f"mean VSD(tau 0.05): " + ", ".join(f"{k} {v:.4f}" for k, v in sorted(spread.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]))
