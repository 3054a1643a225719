#!/usr/bin/env python3
# Compares a glassbench RGB image with the Cycles rendering of the same scene
# (scripts/pathtrace_check.py; docs/pathtrace.md). Debian's python3-numpy and python3-opencv.
#
#   pathtrace_compare.py GLASSBENCH_SCENE_DIR CYCLES_DIR [--image 0] [--reference CYCLES_DIR2]
#       [--json OUT.json]
#
# GLASSBENCH_SCENE_DIR is a rendered scene folder (rgb/, material/); CYCLES_DIR holds cycles.png,
# glass.png, shadow_free.png and shadow_cast.png. Prints, for glassbench against Cycles (and, with
# --reference, for the Cycles image against a second Cycles rendering, e.g. 16 spp against 1024):
#   exposure        mean linear luminance of the non-glass pixels, glassbench / Cycles
#   silhouette_iou  IoU of the glass pixels (glassbench: material/ code 1; Cycles: glass.png > 127)
#   glass_off_20    fraction of glass pixels whose value differs by more than 20 of 255 levels in
#                   some channel
#   edge_grad_corr  Pearson correlation of the Sobel gradient magnitudes of the grey images over
#                   the pixels within 2 px of a glass silhouette (either image's)
#   shadow_mean     mean linear luminance in the straight-line shadow of the glass (lit by the
#                   point light without the glass, not with it as an opaque body; glass pixels
#                   excluded), glassbench and Cycles, and each as a fraction of the mean just
#                   outside the shadow (a 3 px ring of lit surface)
# Exit 2 with a message for missing or mismatched files; exit 1 when one of the --min-iou,
# --max-exposure-error, --min-edge-corr expectations fails.
import argparse
import json
import os
import sys

import cv2
import numpy as np


def fail(message):
    sys.stderr.write("pathtrace_compare.py: error: %s\n" % message)
    sys.exit(2)


def read(path, flags=cv2.IMREAD_COLOR):
    image = cv2.imread(path, flags)
    if image is None:
        fail("%s: cannot read the image" % path)
    return image


def linear(bgr8):
    v = bgr8.astype(np.float64) / 255.0
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def luminance(bgr8):
    lin = linear(bgr8)
    return 0.0722 * lin[..., 0] + 0.7152 * lin[..., 1] + 0.2126 * lin[..., 2]


def band(mask, radius):
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1))
    m = mask.astype(np.uint8)
    return (cv2.dilate(m, k) > 0) & ~(cv2.erode(m, k) > 0)


def grad(bgr8):
    grey = cv2.cvtColor(bgr8, cv2.COLOR_BGR2GRAY).astype(np.float64)
    gx = cv2.Sobel(grey, cv2.CV_64F, 1, 0, ksize=3)
    gy = cv2.Sobel(grey, cv2.CV_64F, 0, 1, ksize=3)
    return np.hypot(gx, gy)


def correlation(a, b):
    a, b = a - a.mean(), b - b.mean()
    d = np.sqrt((a * a).sum() * (b * b).sum())
    return float((a * b).sum() / d) if d > 0 else float("nan")


def compare(test, ref, gb_glass, cy_glass, shadow, ring):
    """Figures of image `test` against image `ref` (both 8-bit BGR)."""
    out = {}
    other = ~(gb_glass | cy_glass)
    out["exposure"] = float(luminance(test)[other].mean() / luminance(ref)[other].mean())
    glass = gb_glass
    diff = np.abs(test.astype(np.int32) - ref.astype(np.int32)).max(axis=2)
    out["glass_off_20"] = float((diff[glass] > 20).mean())
    edges = band(gb_glass, 2) | band(cy_glass, 2)
    out["edge_grad_corr"] = correlation(grad(test)[edges], grad(ref)[edges])
    out["edge_pixels"] = int(edges.sum())
    if shadow.any() and ring.any():
        lt, lr = luminance(test), luminance(ref)
        out["shadow_mean_test"] = float(lt[shadow].mean())
        out["shadow_mean_ref"] = float(lr[shadow].mean())
        out["shadow_ratio_test"] = float(lt[shadow].mean() / lt[ring].mean())
        out["shadow_ratio_ref"] = float(lr[shadow].mean() / lr[ring].mean())
        out["shadow_pixels"] = int(shadow.sum())
    return out


def main():
    p = argparse.ArgumentParser(description="glassbench RGB against Cycles (docs/pathtrace.md)")
    p.add_argument("scene_dir", help="a glassbench scene folder (rgb/, material/)")
    p.add_argument("cycles_dir", help="pathtrace_check.py's output folder")
    p.add_argument("--image", type=int, default=0, help="image id in the scene folder")
    p.add_argument("--reference", help="a second Cycles folder: also compare cycles_dir's image "
                                       "with its cycles.png (noise of the path tracer)")
    p.add_argument("--json", help="write the figures to this file")
    p.add_argument("--min-iou", type=float, help="exit 1 when the silhouette IoU is below this")
    p.add_argument("--max-exposure-error", type=float,
                   help="exit 1 when |exposure - 1| (glassbench against cycles_dir) exceeds this")
    p.add_argument("--min-edge-corr", type=float,
                   help="exit 1 when the edge gradient correlation is below this")
    a = p.parse_args()
    name = "%06d.png" % a.image
    gb = read(os.path.join(a.scene_dir, "rgb", name))
    material = read(os.path.join(a.scene_dir, "material", name), cv2.IMREAD_UNCHANGED)
    cy = read(os.path.join(a.cycles_dir, "cycles.png"))
    cy_glass = read(os.path.join(a.cycles_dir, "glass.png"), cv2.IMREAD_GRAYSCALE) > 127
    free = luminance(read(os.path.join(a.cycles_dir, "shadow_free.png")))
    cast = luminance(read(os.path.join(a.cycles_dir, "shadow_cast.png")))
    if gb.shape != cy.shape or material.shape[:2] != gb.shape[:2]:
        fail("image sizes differ: glassbench %s, material %s, Cycles %s"
             % (gb.shape, material.shape, cy.shape))
    gb_glass = material == 1
    k3 = np.ones((3, 3), np.uint8)
    seen_glass = cv2.dilate((gb_glass | cy_glass).astype(np.uint8), k3) > 0
    lit = free > 0.02
    # Eroded by one pixel: the penumbra of the 4-spp mask renders is not counted.
    shadow = cv2.erode(((cast < 0.5 * free) & lit & ~seen_glass).astype(np.uint8), k3) > 0
    ring = (cv2.dilate(shadow.astype(np.uint8), np.ones((7, 7), np.uint8)) > 0) & ~shadow & \
        (cast > 0.9 * free) & lit & ~seen_glass
    figures = {"silhouette_iou": float((gb_glass & cy_glass).sum() / max(1, (gb_glass | cy_glass).sum())),
               "glass_pixels": int(gb_glass.sum()),
               "glassbench_vs_cycles": compare(gb, cy, gb_glass, cy_glass, shadow, ring)}
    with open(os.path.join(a.cycles_dir, "cycles.json"), encoding="utf-8") as f:
        figures["cycles"] = json.load(f)
    if a.reference:
        ref = read(os.path.join(a.reference, "cycles.png"))
        figures["cycles_vs_reference"] = compare(cy, ref, gb_glass, cy_glass, shadow, ring)
        figures["glassbench_vs_reference"] = compare(gb, ref, gb_glass, cy_glass, shadow, ring)
        with open(os.path.join(a.reference, "cycles.json"), encoding="utf-8") as f:
            figures["reference"] = json.load(f)
    print("silhouette IoU of glass %.3f (%d glassbench glass pixels)"
          % (figures["silhouette_iou"], figures["glass_pixels"]))
    for key in ("glassbench_vs_cycles", "glassbench_vs_reference", "cycles_vs_reference"):
        if key not in figures:
            continue
        f = figures[key]
        line = ("%-24s exposure %.3f  glass >20 levels off %.3f  edge gradient corr %.3f"
                % (key, f["exposure"], f["glass_off_20"], f["edge_grad_corr"]))
        if "shadow_mean_test" in f:
            line += ("  glass shadow: %.4f vs %.4f (%.2f vs %.2f of the lit ring, %d px)"
                     % (f["shadow_mean_test"], f["shadow_mean_ref"], f["shadow_ratio_test"],
                        f["shadow_ratio_ref"], f["shadow_pixels"]))
        print(line)
    if a.json:
        with open(a.json, "w", encoding="utf-8") as out:
            json.dump(figures, out, indent=1)
    f = figures["glassbench_vs_cycles"]
    failed = []
    if a.min_iou is not None and not figures["silhouette_iou"] >= a.min_iou:
        failed.append("silhouette IoU %.3f < %g" % (figures["silhouette_iou"], a.min_iou))
    if a.max_exposure_error is not None and not abs(f["exposure"] - 1.0) <= a.max_exposure_error:
        failed.append("exposure %.3f off 1 by more than %g" % (f["exposure"], a.max_exposure_error))
    if a.min_edge_corr is not None and not f["edge_grad_corr"] >= a.min_edge_corr:
        failed.append("edge gradient correlation %.3f < %g" % (f["edge_grad_corr"], a.min_edge_corr))
    for message in failed:
        sys.stderr.write("pathtrace_compare.py: expectation failed: %s\n" % message)
    if failed:
        sys.exit(1)


if __name__ == "__main__":
    main()
