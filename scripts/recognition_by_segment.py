#!/usr/bin/env python3
"""Where recognition went wrong: for each method and object, the images whose top-scoring estimate
(the one Fig. 9 of papers/000 scores) is the right model on the object, a wrong model on the object, or
any model somewhere else in the image, and those without an estimate.

Usage: scripts/recognition_by_segment.py EVALUATION_DIR MODELS_DIR

EVALUATION_DIR is an evaluation folder (`glassbench evaluate`, or a run folder's evaluation/: estimates.csv
and gt.csv); MODELS_DIR the dataset's models/ (models_info.json for the diameters, models_glassbench.json
for the names). "On the object": the estimate's origin projects within one object diameter (in pixels
at the object's depth) of the ground-truth origin's projection; a wrong model there is a misreading of
the object's own segment, one farther away a fit to another segment (a hole in the room, the band
beyond the table). Images with several ground-truth objects are skipped (the classification assumes one).
Standard library only.
"""
import csv
import collections
import json
import math
import os
import sys


def vec(text):
    return [float(x) for x in text.split()]


def project(t, fx, fy, cx, cy):
    return (fx * t[0] / t[2] + cx, fy * t[1] / t[2] + cy)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    evaluation, models = sys.argv[1], sys.argv[2]
    info = json.load(open(os.path.join(models, "models_info.json"), encoding="utf-8"))
    names_path = os.path.join(models, "models_glassbench.json")
    names = {}
    if os.path.exists(names_path):
        names = {k: v["name"] for k, v in json.load(open(names_path, encoding="utf-8"))["models"].items()}
    gts = collections.defaultdict(list)
    for row in csv.DictReader(open(os.path.join(evaluation, "gt.csv"), encoding="utf-8")):
        gts[(row["scene_id"], row["im_id"])].append(row)
    estimates = collections.defaultdict(list)
    methods = []
    for row in csv.DictReader(open(os.path.join(evaluation, "estimates.csv"), encoding="utf-8")):
        estimates[(row["method"], row["scene_id"], row["im_id"])].append(row)
        if row["method"] not in methods:
            methods.append(row["method"])
    kinds = ["right model on the object", "wrong model on the object", "top estimate elsewhere",
             "no estimate"]
    print("| method | object | images | " + " | ".join(kinds) + " |")
    print("| --- | --- |" + " ---: |" * (len(kinds) + 1))
    for method in methods:
        table = collections.defaultdict(collections.Counter)
        for image, rows in gts.items():
            if len(rows) != 1:
                continue
            gt = rows[0]
            obj = gt["obj_id"]
            name = names.get(obj, obj)
            es = estimates.get((method,) + image, [])
            if not es:
                table[name][kinds[3]] += 1
                continue
            top = max(es, key=lambda r: float(r["score"]))
            k = [float(gt[c]) for c in ("fx", "fy", "cx", "cy")]
            t_gt, t_est = vec(gt["cam_from_obj_t"]), vec(top["t"])
            if t_est[2] <= 0:
                table[name][kinds[2]] += 1
                continue
            u_gt, u_est = project(t_gt, *k), project(t_est, *k)
            reach = k[0] * info[obj]["diameter"] / 1000.0 / t_gt[2]
            on_object = math.dist(u_gt, u_est) <= reach
            if not on_object:
                table[name][kinds[2]] += 1
            else:
                table[name][kinds[0] if top["obj_id"] == obj else kinds[1]] += 1
        for name in sorted(table):
            counts = table[name]
            print(f"| {method} | {name.replace('_', chr(92) + '_')} | {sum(counts.values())} | "
                  + " | ".join(str(counts[k]) for k in kinds) + " |")


if __name__ == "__main__":
    main()
