#!/usr/bin/env python3
"""A BOP dataset of the first N images of each scene of another, for scoring a method that ran on
those images only (an external program's --first-images, a quick look): the scenes' JSON files
(scene_camera, scene_gt, scene_gt_info) filtered to those images, everything else linked.

    scripts/subset_dataset.py DATASET OUT --first-images 20 [--split test]
"""

import argparse
import json
import os
import sys
from pathlib import Path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dataset", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--first-images", type=int, required=True)
    parser.add_argument("--split", default="test")
    args = parser.parse_args()
    if args.first_images < 1:
        sys.exit("--first-images: expected 1 or more")
    split = args.dataset / args.split
    if not split.is_dir():
        sys.exit(f"{split}: no such split folder")
    args.out.mkdir(parents=True, exist_ok=True)
    kept = {}  # scene id -> the image ids kept
    for scene in sorted(p for p in split.iterdir() if p.is_dir() and p.name.isdigit()):
        cameras = json.loads((scene / "scene_camera.json").read_text())
        kept[int(scene.name)] = sorted(cameras, key=int)[: args.first_images]
    for entry in args.dataset.iterdir():
        if entry.name == args.split or (args.out / entry.name).exists():
            continue
        if entry.name.startswith(args.split + "_targets") and entry.suffix == ".json":
            targets = [t for t in json.loads(entry.read_text())
                       if str(t["im_id"]) in kept.get(t["scene_id"], [])]
            (args.out / entry.name).write_text(json.dumps(targets, indent=2))
        else:
            os.symlink(entry.resolve(), args.out / entry.name)
    for scene in sorted(p for p in split.iterdir() if p.is_dir() and p.name.isdigit()):
        target = args.out / args.split / scene.name
        target.mkdir(parents=True, exist_ok=True)
        cameras = json.loads((scene / "scene_camera.json").read_text())
        keep = kept[int(scene.name)]
        for entry in scene.iterdir():
            if entry.suffix == ".json":
                data = json.loads(entry.read_text())
                if isinstance(data, dict) and set(data) <= set(cameras):
                    data = {k: data[k] for k in keep if k in data}
                (target / entry.name).write_text(json.dumps(data, indent=2))
            elif not (target / entry.name).exists():
                os.symlink(entry.resolve(), target / entry.name)
        print(f"scene {scene.name}: {len(keep)} of {len(cameras)} images", file=sys.stderr)


if __name__ == "__main__":
    main()
