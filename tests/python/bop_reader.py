#!/usr/bin/env python3
"""An independent reader of a glassbench dataset, written from the BOP format's documentation and the
BOP toolkit's inout.py conventions (file names, JSON keys with integer ids as strings, millimetres,
cam_R_m2c / cam_t_m2c, cam_R_w2c / cam_t_w2c, 16-bit depth times depth_scale in mm), sharing no code
with glassbench. It checks the train and test splits, test_targets_bop19.json and test_targets_bop24.json,
models_eval/ (meshes with faces, read as inout.load_ply reads them, and their models_info.json) by their geometry:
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


def load_ply(path):
    """A binary or ASCII PLY as the BOP toolkit's inout.load_ply reads it: the vertex properties by their
    declared types (float, double, int, uint, uchar), faces as `property list uchar|int int|uint
    vertex_indices` with three corners; any other face property is a failure here (the toolkit skips
    its declaration but not its bytes, so it would misread every face after the first)."""
    formats = {"float": ("<f4", 4), "double": ("<f8", 8), "int": ("<i4", 4), "uint": ("<u4", 4),
               "uchar": ("u1", 1)}
    with open(path, "rb") as f:
        n_pts = n_faces = 0
        pt_props, face_list, section, binary, problems = [], None, None, False, []
        while True:
            line = f.readline().decode("utf8").rstrip("\r\n")
            words = line.split()
            if line.startswith("format"):
                binary = "binary" in line
                if binary and "little" not in line:
                    problems.append("not little endian")
            elif line.startswith("element vertex"):
                n_pts, section = int(words[-1]), "vertex"
            elif line.startswith("element face"):
                n_faces, section = int(words[-1]), "face"
            elif line.startswith("element"):
                section = "other"
                problems.append(f"element the toolkit does not read: {line}")
            elif line.startswith("property list") and section == "face":
                if words[-1] not in ("vertex_indices", "vertex_index"):
                    problems.append(f"face list the toolkit does not read: {line}")
                face_list = (words[2], words[3])
            elif line.startswith("property") and section == "vertex":
                if words[1] not in formats:
                    problems.append(f"vertex property type the toolkit cannot read: {line}")
                pt_props.append((words[-1], words[1]))
            elif line.startswith("property") and section == "face":
                problems.append(f"face property the toolkit would misread: {line}")
            elif line == "end_header":
                break
        if problems:
            return None, problems
        names = [p[0] for p in pt_props]
        if binary:
            dtype = np.dtype([(n, formats[t][0]) for n, t in pt_props])
            verts = np.frombuffer(f.read(n_pts * dtype.itemsize), dtype=dtype, count=n_pts)
            pts = np.stack([verts["x"], verts["y"], verts["z"]], axis=1).astype(np.float64)
            faces = np.zeros((n_faces, 3), np.int64)
            if n_faces:
                cnt_t, idx_t = formats[face_list[0]], formats[face_list[1]]
                fdtype = np.dtype([("n", cnt_t[0]), ("i", idx_t[0], (3,))])
                rows = np.frombuffer(f.read(n_faces * fdtype.itemsize), dtype=fdtype, count=n_faces)
                if np.any(rows["n"] != 3):
                    return None, ["a face that is not a triangle"]
                faces = rows["i"].astype(np.int64)
        else:
            rows = [f.readline().split() for _ in range(n_pts)]
            pts = np.array([[float(r[names.index(a)]) for a in "xyz"] for r in rows])
            faces = np.array([[int(v) for v in f.readline().split()[1:4]] for _ in range(n_faces)], np.int64)
        return {"pts": pts, "faces": faces}, []


def load_ply_any(path):
    """models/ PLYs (glassbench writes face materials there, which only models_eval/ must not have)."""
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("utf8").rstrip("\r\n")
            header.append(line)
            if line == "end_header":
                break
        body = f.read()
    n_pts = next(int(l.split()[-1]) for l in header if l.startswith("element vertex"))
    n_faces = next(int(l.split()[-1]) for l in header if l.startswith("element face"))
    types = {"float": "<f4", "double": "<f8", "int": "<i4", "uint": "<u4", "uchar": "u1"}
    section, vprops, fprops = None, [], []
    for l in header:
        w = l.split()
        if l.startswith("element"):
            section = w[1]
        elif l.startswith("property list"):
            fprops.append(("n", types[w[2]]))
            fprops.append(("i", types[w[3]], (3,)))
        elif l.startswith("property"):
            (vprops if section == "vertex" else fprops).append((w[-1], types[w[1]]))
    vdt, fdt = np.dtype(vprops), np.dtype(fprops)
    verts = np.frombuffer(body, dtype=vdt, count=n_pts)
    faces = np.frombuffer(body, dtype=fdt, count=n_faces, offset=n_pts * vdt.itemsize)
    return {"pts": np.stack([verts["x"], verts["y"], verts["z"]], 1).astype(np.float64),
            "faces": faces["i"].astype(np.int64)}, []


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

    # models_eval/: the toolkit's eval models (meshes with faces, mm) and their own models_info.json,
    # the same entries as models/models_info.json (diameters, boxes, symmetries).
    eval_info = load_json(os.path.join(root, "models_eval", "models_info.json"), True)
    check(eval_info == models_info, "models_eval/models_info.json differs from models/models_info.json")
    for obj_id, info in models_info.items():
        model, problems = load_ply(os.path.join(root, "models_eval", f"obj_{obj_id:06d}.ply"))
        check(not problems, f"models_eval/obj_{obj_id:06d}.ply: {problems}")
        if model is None:
            continue
        pts, faces = model["pts"], model["faces"]
        check(len(faces) > 0, f"models_eval/obj_{obj_id:06d}.ply has no faces")
        check(faces.min() >= 0 and faces.max() < len(pts), f"models_eval/obj_{obj_id:06d}.ply: face index range")
        used = np.zeros(len(pts), bool)
        used[faces.ravel()] = True
        check(used.mean() > 0.95, f"models_eval/obj_{obj_id:06d}.ply: {used.mean():.3f} of the points on a face")
        lo, size = np.array([info["min_x"], info["min_y"], info["min_z"]]), np.array(
            [info["size_x"], info["size_y"], info["size_z"]])
        check(np.all(pts.min(0) >= lo - 0.01) and np.all(pts.max(0) <= lo + size + 0.01),
              f"models_eval/obj_{obj_id:06d}.ply: points outside models_info's box (mm)")
        # The diameter (largest vertex distance of models/, mm) bounds the eval points' spread.
        spread = np.linalg.norm(pts.max(0) - pts.min(0))
        check(0.5 * info["diameter"] < spread < 1.8 * info["diameter"],
              f"models_eval/obj_{obj_id:06d}.ply: box diagonal {spread:.1f} mm vs diameter {info['diameter']:.1f}")
        # Faces follow the surface: their total area is of the order of the models/ mesh's (a bumpier
        # polyhedron over random surface samples has more: 1.17 and 1.42 times on this scene's box and
        # glass; how it renders is checked in the unit test EmbreeDepthRenderer.EvalMeshRendersLikeTheModel).
        a, b, c = pts[faces[:, 0]], pts[faces[:, 1]], pts[faces[:, 2]]
        area_eval = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
        full, full_problems = load_ply_any(os.path.join(root, "models", f"obj_{obj_id:06d}.ply"))
        a, b, c = full["pts"][full["faces"][:, 0]], full["pts"][full["faces"][:, 1]], full["pts"][full["faces"][:, 2]]
        area_full = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
        check(0.8 < area_eval / area_full < 1.6,
              f"models_eval/obj_{obj_id:06d}.ply: area {area_eval:.0f} mm2 vs models/ {area_full:.0f} mm2")

    test = read_split(root, "test", camera)
    for scene_id, (cams, _, infos, _) in test.items():
        for im_id, cam in cams.items():
            check(len(cam["cam_K"]) == 9 and "depth_scale" in cam, f"test/{scene_id:06d}/{im_id}: cam_K, depth_scale")
        for im_id, im_infos in infos.items():
            for info in im_infos:
                check(all(k in info for k in ("bbox_obj", "bbox_visib", "px_count_all", "px_count_valid",
                                              "px_count_visib", "visib_fract")),
                      f"test/{scene_id:06d}/{im_id}: scene_gt_info keys")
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

    # BOP24's targets (eval_bop24_pose.py): {scene_id, im_id} once per test image.
    targets24 = load_json(os.path.join(root, "test_targets_bop24.json"))
    got24 = [(t["scene_id"], t["im_id"]) for t in targets24]
    want24 = sorted((scene_id, im_id) for scene_id, (_, gts, _, _) in test.items() for im_id in gts)
    check(got24 == want24 and all(set(t) == {"scene_id", "im_id"} for t in targets24),
          f"test_targets_bop24.json: {got24} but the test split has {want24}")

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
    print(f"ok: {len(test)} test scenes, {len(train)} train scenes, {len(targets)} BOP19 targets, "
          f"{len(targets24)} BOP24 targets, {len(models_info)} eval models")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
