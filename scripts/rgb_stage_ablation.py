#!/usr/bin/env python3
"""Which stage of kinect_v1_real costs a method an object: one scene rendered under the plain preset, the
calibrated one, the calibrated one with each RGB stage and each part of its depth side off in turn, and the
plain preset with the calibrated RGB chain alone, then one variant estimated on each
(training on the models of MODELS_ROOT, every model's fit written), evaluated by `glassbench evaluate`, and
scored: the images whose top-scoring estimate is the object's model, and those whose estimate matched to
the object lies within 2 cm of it (te).

Usage: scripts/rgb_stage_ablation.py GLASSBENCH SCENE.yaml FRAMES MODELS_ROOT OUT_DIR [VARIANT]

SCENE.yaml must hold one object and name `sensor: {preset: kinect_v1}` on a line of its own (the line is
replaced per row). MODELS_ROOT is a BOP dataset root whose models/ are trained on (e.g. a suite run's
dataset/, holding all the objects a recognition must tell apart). glassbench resumes renders and keeps
nothing else, so a second call re-renders nothing. Standard library only.
"""
import csv
import collections
import json
import os
import subprocess
import sys

# The blur off is the whole PSF off: its core and its halo.
NO_BLUR = "blur_sigma_px: 0, blur_halo_weight: 0"
NO_RGB = NO_BLUR + ", shot_gain_e_per_dn: 0, read_noise_dn: 0, bayer: false"
NO_DEPTH = "lateral_noise_scale: 0, edge_hole_px: 0, speckle_density: 0"
# None: kinect_v1 with the RGB chain kinect_v1_real's render recorded (its scene_meta.json), so that the
# row follows the preset instead of a copy of its values.
SENSORS = [
    ("kinect_v1 (plain)", "{preset: kinect_v1}"),
    ("kinect_v1_real", "{preset: kinect_v1_real}"),
    ("kinect_v1_real, no blur", "{preset: kinect_v1_real, rgb_realism: {%s}}" % NO_BLUR),
    ("kinect_v1_real, no noise",
     "{preset: kinect_v1_real, rgb_realism: {shot_gain_e_per_dn: 0, read_noise_dn: 0}}"),
    ("kinect_v1_real, no Bayer", "{preset: kinect_v1_real, rgb_realism: {bayer: false}}"),
    ("kinect_v1_real, no RGB stage", "{preset: kinect_v1_real, rgb_realism: {%s}}" % NO_RGB),
    # The depth side of the calibrated preset, one part off at a time, and the RGB chain alone.
    ("kinect_v1_real, no depth stage", "{preset: kinect_v1_real, depth_realism: {%s}}" % NO_DEPTH),
    ("kinect_v1_real, no registration", "{preset: kinect_v1_real, registration: {enabled: false}}"),
    ("kinect_v1_real, near limit 0.8 m", "{preset: kinect_v1_real, z_min: 0.8}"),
    ("kinect_v1_real, no RGB stage, no depth stage (registration and near limit only)",
     "{preset: kinect_v1_real, rgb_realism: {%s}, depth_realism: {%s}}" % (NO_RGB, NO_DEPTH)),
    ("kinect_v1 with kinect_v1_real's RGB chain", None),
    # What session 18's depth calibration took out of the preset, put back one at a time.
    ("kinect_v1_real with the occlusion band (half the 9 px window)",
     "{preset: kinect_v1_real, occlusion_band_px: 4}"),
    ("kinect_v1_real with the D435's scattering spots on glass (coverage 0.5)",
     "{preset: kinect_v1_real, scatter_coverage: 0.5}"),
]
REAL_ROW = 1
PLAIN_LINE = "sensor: {preset: kinect_v1}"


def recorded_rgb_chain(dataset):
    """The rgb_realism block a render recorded (scene_meta.json's scene.sensor), as YAML flow (JSON)."""
    meta = os.path.join(dataset, "test", "000001", "scene_meta.json")
    chain = json.load(open(meta, encoding="utf-8"))["scene"]["sensor"].get("rgb_realism")
    if not chain:
        sys.exit(f"{meta}: records no rgb_realism")
    return json.dumps(chain)


def run(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def score(evaluation):
    """(images, recognised, own estimate within 2 cm) from a `glassbench evaluate` folder: the image's
    top-scoring estimate is the object's model; the estimate the evaluation matched to the object has te
    below 2 cm."""
    gt = {}
    for row in csv.DictReader(open(os.path.join(evaluation, "gt.csv"), encoding="utf-8")):
        image = (row["scene_id"], row["im_id"])
        if image in gt:
            sys.exit(f"{evaluation}: image {image} holds several objects; the ablation needs one")
        gt[image] = row["obj_id"]
    per_image = collections.defaultdict(list)
    for row in csv.DictReader(open(os.path.join(evaluation, "errors.csv"), encoding="utf-8")):
        per_image[(row["scene_id"], row["im_id"])].append(row)
    recognised = within = 0
    for image, obj in gt.items():
        rows = per_image.get(image, [])
        if not rows:
            continue
        recognised += max(rows, key=lambda r: float(r["score"]))["obj_id"] == obj
        within += any(r["gt_id"] != "-1" and float(r["te"]) < 0.02 for r in rows)
    return len(gt), recognised, within


def main():
    if len(sys.argv) not in (6, 7):
        sys.exit(__doc__)
    glassbench, scene, frames, models_root, out = sys.argv[1:6]
    variant = sys.argv[6] if len(sys.argv) == 7 else "lysenkov2012"
    text = open(scene, encoding="utf-8").read()
    if text.count(PLAIN_LINE + "\n") != 1:
        sys.exit(f"{scene}: needs the line '{PLAIN_LINE}' once")
    os.makedirs(out, exist_ok=True)
    print(f"| sensor | images | recognised | own estimate within 2 cm |")
    print("| --- | ---: | ---: | ---: |")
    for i, (name, sensor) in enumerate(SENSORS):
        if sensor is None:
            sensor = "{preset: kinect_v1, rgb_realism: %s}" % recorded_rgb_chain(
                os.path.join(out, f"sensor_{REAL_ROW}"))
        yaml_path = os.path.join(out, f"sensor_{i}.yaml")
        with open(yaml_path, "w", encoding="utf-8") as f:
            f.write(text.replace(PLAIN_LINE + "\n", f"sensor: {sensor}\n"))
        dataset = os.path.join(out, f"sensor_{i}")
        results = os.path.join(dataset, f"{variant.replace('/', '-')}_sensor{i}-test.csv")
        run(glassbench, "render", yaml_path, "--out", dataset, "--frames", frames, "--quiet")
        run(glassbench, "estimate", "--dataset", dataset, "--models-root", models_root, "--variant", variant,
            "--every-model", "--out", results, "--quiet")
        evaluation = os.path.join(dataset, "evaluation")
        run(glassbench, "evaluate", "--dataset", dataset, "--results", results, "--metrics", "add",
            "--out", evaluation)
        images, recognised, within = score(evaluation)
        print(f"| {name} | {images} | {recognised} | {within} |", flush=True)


if __name__ == "__main__":
    main()
