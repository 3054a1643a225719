#!/usr/bin/env python3
"""An independent reader of a glassbench dataset, written from the BOP format's documentation and the
BOP toolkit's inout.py conventions (file names, JSON keys with integer ids as strings, millimetres,
cam_R_m2c / cam_t_m2c, cam_R_w2c / cam_t_w2c, 16-bit depth times depth_scale in mm), sharing no code
with glassbench. It checks the train and test splits and test_targets_bop19.json by their geometry:
objects stay fixed in the world while the camera moves, measured table points lie on z = 0, masks and
their counts agree, the training views lie on their rings. Usage: bop_reader.py DATASET_DIR
"""

import json
import os
import sys

import cv2
import numpy as np

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def load_json(path, keys_to_int=False):
    with open(path) as f:
        content = json.load(f)
    if keys_to_int:
        content = {int(k): v for k, v in content.items()}
    return content


def rigid(R, t):
    T = np.eye(4)
    T[:3, :3] = np.asarray(R, dtype=float).reshape(3, 3)
    T[:3, 3] = np.asarray(t, dtype=float).reshape(3)
    return T


def read_split(root, split, camera):
    """Every scene of a split as {scene_id: (scene_camera, scene_gt, scene_gt_info, dir)}."""
    scenes = {}
    split_dir = os.path.join(root, split)
    for name in sorted(os.listdir(split_dir)):
        check(len(name) == 6 and name.isdigit(), f"{split}/{name}: not a six-digit scene id")
        d = os.path.join(split_dir, name)
        cams = load_json(os.path.join(d, "scene_camera.json"), True)
        gts = load_json(os.path.join(d, "scene_gt.json"), True)
        infos = load_json(os.path.join(d, "scene_gt_info.json"), True)
        check(set(cams) == set(gts) == set(infos), f"{split}/{name}: the three files list other images")
        scenes[int(name)] = (cams, gts, infos, d)
    return scenes


def check_images(split, scene_id, scene, camera):
    cams, gts, infos, d = scene
    w, h = camera["width"], camera["height"]
    for im_id, cam in cams.items():
        where = f"{split}/{scene_id:06d}/{im_id:06d}"
        K = np.asarray(cam["cam_K"], dtype=float).reshape(3, 3)
        check(np.allclose(K, [[camera["fx"], 0, camera["cx"]], [0, camera["fy"], camera["cy"]], [0, 0, 1]]),
              f"{where}: cam_K differs from camera.json")
        rgb = cv2.imread(os.path.join(d, "rgb", f"{im_id:06d}.png"), cv2.IMREAD_UNCHANGED)
        check(rgb is not None and rgb.shape == (h, w, 3) and rgb.dtype == np.uint8, f"{where}: rgb")
        depth = cv2.imread(os.path.join(d, "depth", f"{im_id:06d}.png"), cv2.IMREAD_UNCHANGED)
        check(depth is not None and depth.shape == (h, w) and depth.dtype == np.uint16, f"{where}: depth")
        for gt_id, (gt, info) in enumerate(zip(gts[im_id], infos[im_id])):
            mask = cv2.imread(os.path.join(d, "mask_visib", f"{im_id:06d}_{gt_id:06d}.png"),
                              cv2.IMREAD_UNCHANGED)
            check(mask is not None and mask.shape == (h, w), f"{where}: mask_visib {gt_id}")
            count = int(np.count_nonzero(mask))
            check(count == info["px_count_visib"], f"{where}/{gt_id}: px_count_visib {info['px_count_visib']} "
                  f"but the mask has {count} pixels")
            if count > 0:
                ys, xs = np.nonzero(mask)
                box = [int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1)]
                check(box == info["bbox_visib"], f"{where}/{gt_id}: bbox_visib {info['bbox_visib']} vs mask {box}")


def world_from_cam(cam):
    return np.linalg.inv(rigid(cam["cam_R_w2c"], cam["cam_t_w2c"]))


def check_static_objects(split, scene_id, scene):
    """world_from_obj = world_from_cam * cam_from_obj is the same in every image of a scene."""
    cams, gts, _, _ = scene
    first = None
    for im_id in sorted(cams):
        poses = [world_from_cam(cams[im_id]) @ rigid(g["cam_R_m2c"], g["cam_t_m2c"]) for g in gts[im_id]]
        if first is None:
            first = poses
            continue
        check(len(poses) == len(first), f"{split}/{scene_id:06d}/{im_id:06d}: another number of objects")
        for a, b in zip(poses, first):
            check(np.abs(a[:3, 3] - b[:3, 3]).max() < 0.05 and np.abs(a[:3, :3] - b[:3, :3]).max() < 1e-5,
                  f"{split}/{scene_id:06d}/{im_id:06d}: an object moved in the world between images")
    return first


def check_table_plane(scene_id, scene, camera):
    """Measured depth outside every silhouette back-projects onto the table plane z = 0 (mm)."""
    cams, gts, _, d = scene
    heights = []
    for im_id, cam in cams.items():
        depth = cv2.imread(os.path.join(d, "depth", f"{im_id:06d}.png"), cv2.IMREAD_UNCHANGED)
        z = depth.astype(float) * cam.get("depth_scale", camera["depth_scale"])  # mm
        free = z > 0
        for gt_id in range(len(gts[im_id])):
            mask = cv2.imread(os.path.join(d, "mask", f"{im_id:06d}_{gt_id:06d}.png"), cv2.IMREAD_UNCHANGED)
            free &= mask == 0
        ys, xs = np.nonzero(free)
        K = np.asarray(cam["cam_K"], dtype=float).reshape(3, 3)
        p = np.stack([(xs - K[0, 2]) / K[0, 0] * z[ys, xs], (ys - K[1, 2]) / K[1, 1] * z[ys, xs], z[ys, xs],
                      np.ones(len(xs))])
        heights.append((world_from_cam(cam) @ p)[2])
    heights = np.abs(np.concatenate(heights))
    check(len(heights) > 1000, f"test/{scene_id:06d}: too few measured table pixels ({len(heights)})")
    check(np.median(heights) < 3.0 and np.percentile(heights, 90) < 10.0,
          f"test/{scene_id:06d}: table points lie {np.median(heights):.2f} mm (median) off z = 0")


def main(root):
    camera = load_json(os.path.join(root, "camera.json"))
    models_info = load_json(os.path.join(root, "models", "models_info.json"), True)
    for obj_id, info in models_info.items():
        check(info["diameter"] > 0 and all(k in info for k in ("min_x", "size_x", "min_z", "size_z")),
              f"models_info {obj_id}")
        check(os.path.exists(os.path.join(root, "models", f"obj_{obj_id:06d}.ply")), f"obj_{obj_id:06d}.ply")

    test = read_split(root, "test", camera)
    for scene_id, scene in test.items():
        check_images("test", scene_id, scene, camera)
        check_static_objects("test", scene_id, scene)
        check_table_plane(scene_id, scene, camera)

    # Targets: the BOP19 rule (instances visible from at least 10 %) over every image.
    targets = load_json(os.path.join(root, "test_targets_bop19.json"))
    want = {}
    for scene_id, (_, gts, infos, _) in test.items():
        for im_id in gts:
            for gt, info in zip(gts[im_id], infos[im_id]):
                if info["visib_fract"] >= 0.1:
                    key = (scene_id, im_id, gt["obj_id"])
                    want[key] = want.get(key, 0) + 1
    got = {(t["scene_id"], t["im_id"], t["obj_id"]): t["inst_count"] for t in targets}
    check(got == want, f"test_targets_bop19.json: {got} but the ground truth gives {want}")

    # The train split: one scene per object (scene_id = obj_id), the object alone, its views on
    # rings at a fixed distance from its box centre.
    train = read_split(root, "train", camera)
    check(set(train) == set(models_info), f"train scenes {sorted(train)} vs models {sorted(models_info)}")
    for scene_id, scene in train.items():
        check_images("train", scene_id, scene, camera)
        poses = check_static_objects("train", scene_id, scene)
        cams, gts, _, _ = scene
        check(len(cams) == 6, f"train/{scene_id:06d}: {len(cams)} images, the grid has 2 x 3")
        check(all(len(g) == 1 and g[0]["obj_id"] == scene_id for g in gts.values()),
              f"train/{scene_id:06d}: not its object alone")
        info = models_info[scene_id]
        centre_in_obj = np.array([info["min_x"] + info["size_x"] / 2, info["min_y"] + info["size_y"] / 2,
                                  info["min_z"] + info["size_z"] / 2, 1.0])
        centre = poses[0] @ centre_in_obj
        for im_id, cam in cams.items():
            eye = world_from_cam(cam)[:3, 3]
            check(abs(np.linalg.norm(eye - centre[:3]) - 950.0) < 1.0,
                  f"train/{scene_id:06d}/{im_id:06d}: camera {np.linalg.norm(eye - centre[:3]):.1f} mm "
                  "from the object's box centre, the grid says 950")

    if failures:
        for f in failures[:30]:
            print("FAIL:", f)
        print(f"{len(failures)} failures")
        return 1
    print(f"ok: {len(test)} test scenes, {len(train)} train scenes, {len(targets)} targets")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
