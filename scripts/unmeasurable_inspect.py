#!/usr/bin/env python3
"""papers/003's first check (issue 19): how much of each transparent object's depth the simulated
Kinect loses at the Fig. 12 cells, from `glassbench inspect DATASET --json` (its per-image
transparent_depth pooled per scene), as a Markdown table for docs/reproductions/unmeasurable.md.

Usage: glassbench inspect RUN/dataset --json | scripts/unmeasurable_inspect.py RUN/dataset > OUT.md
"""
import json
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    data = json.load(sys.stdin)
    root = sys.argv[1]
    print("| scene | object | cell (row, col) | images | transparent pixels | missing | "
          "missing or > 1 cm wrong |")
    print("| --- | --- | --- | ---: | ---: | ---: | ---: |")
    for scene in data["scenes"]:
        meta = json.load(open(f"{root}/test/{scene['scene_id']:06d}/scene_meta.json"))
        factors = meta.get("factors", {})
        pixels = missing = wrong = 0.0
        for im in scene["image_summaries"]:
            t = im.get("transparent_depth")
            if not t or not t["pixels"]:
                continue
            pixels += t["pixels"]
            missing += t["missing"] * t["pixels"]
            wrong += t["missing_or_wrong_1cm"] * t["pixels"]
        if pixels == 0:
            continue
        print(f"| {scene['scene_id']} | {factors.get('object', '?')} | "
              f"{factors.get('grid_row', '?')}, {factors.get('grid_col', '?')} | "
              f"{scene['images']} | {pixels / scene['images']:.0f} per image | "
              f"{missing / pixels:.3f} | {wrong / pixels:.3f} |")


if __name__ == "__main__":
    main()
