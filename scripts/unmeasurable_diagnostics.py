#!/usr/bin/env python3
"""Why papers/003's Fig. 12 cells come out as they do (issue 19), measured on a fig12 run folder:
Markdown tables for docs/reproductions/unmeasurable.md.

Usage: scripts/unmeasurable_diagnostics.py RUN SECTION > OUT.md

RUN is a `glassbench run scenarios/suites/unmeasurable/fig12.yaml` folder (its dataset/ and
results/); SECTION one of
  nearest   per cell and object: the detection of unmeasurable-area and of
            unmeasurable-area-box-bottom-candidates nearest the object's axis in the table plane, at
            any distance (the success rule counts it within 0.10 m only): its label and distance
  margin    the labelled bottle: how far its window's g lies from the table's mu, |g - mu| / sigma
            = sqrt(-2 ln L) from the detection's score (L = score for opaque, 1 - score for partly
            transparent; the rule's bound is 2), and how much depth its glass and label keep
  scan      every object: the invalid run left of its visible box on the row of the box's centre
            (ground truth; every 5th image) and the sensor's reasons for it (fail_reason/),
            beside the method's scan limit m/2 + 16 = 28 px; and in how many images the box's
            lowest row is invalid from the box to the image border (a transparent candidate
            touching the border is dropped)
The ground truth is read here, by the analysis, never by the method. Pure Python (the PNGs are
decoded with zlib).
"""
import collections
import csv
import json
import math
import statistics
import struct
import sys
import zlib

OBJECT_CLASS = {"wooden_cube": "opaque", "labelled_bottle": "partly_transparent",
                "plastic_bottle": "transparent"}
ROWS = ["front", "middle", "back"]
COLS = ["left", "centre", "right"]
# datasets/include/glassbench/datasets/frame.h, DepthFailReason.
REASONS = {0: "valid", 1: "no surface", 2: "projector shadow", 3: "occlusion band",
           4: "out of range", 5: "weak signal", 6: "grazing angle", 7: "decorrelation",
           8: "specular glint"}
SCAN_LIMIT_PX = 24 // 2 + 16  # UnmeasurableOptions: window_px / 2 + max_extra_run_px


def read_png(path):
    """A non-interlaced 8- or 16-bit greyscale PNG as a list of rows of ints."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, width, height, depth = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if colour != 0 or interlace != 0 or depth not in (8, 16):
                sys.exit(f"{path}: only non-interlaced 8/16-bit greyscale is read here")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    bpp = depth // 8
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for v in range(height):
        f = raw[v * (stride + 1)]
        line = bytearray(raw[v * (stride + 1) + 1:(v + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        prev = line
        if bpp == 1:
            rows.append(list(line))
        else:
            rows.append([line[2 * i] << 8 | line[2 * i + 1] for i in range(width)])
    return rows


def scenes(root):
    out = []
    sid = 1
    while True:
        folder = f"{root}/dataset/test/{sid:06d}"
        try:
            meta = json.load(open(f"{folder}/scene_meta.json"))
        except FileNotFoundError:
            return out
        f = meta["factors"]
        out.append((sid, folder, f["object"], int(f["grid_row"]), int(f["grid_col"])))
        sid += 1


def to_world(cam, p):
    r, t = cam["cam_R_w2c"], cam["cam_t_w2c"]
    d = [p[i] - t[i] for i in range(3)]
    return [sum(r[3 * j + i] * d[j] for j in range(3)) for i in range(3)]


def detections(root, variant):
    out = collections.defaultdict(list)
    path = f"{root}/results/{variant}_glassbench-test.detections.csv"
    for r in csv.DictReader(open(path)):
        out[(int(r["scene_id"]), int(r["im_id"]))].append(
            (r["label"], float(r["score"]), [float(x) for x in r["position"].split()]))
    return out


def nearest(root, sid, folder, dets):
    """Per image: (distance mm in the table plane, label, score) of the detection nearest the
    object's axis, or None."""
    cams = json.load(open(f"{folder}/scene_camera.json"))
    gts = json.load(open(f"{folder}/scene_gt.json"))
    out = []
    for im in sorted(cams, key=int):
        g = to_world(cams[im], gts[im][0]["cam_t_m2c"])
        best = None
        for label, score, p in dets.get((sid, int(im)), []):
            w = to_world(cams[im], p)
            d = math.hypot(w[0] - g[0], w[1] - g[1])
            if best is None or d < best[0]:
                best = (d, label, score)
        out.append(best)
    return out


def fmt(x, digits=0):
    if x is None:
        return "-"
    return "> 38 (L = 0)" if math.isinf(x) else f"{x:.{digits}f}"


def section_nearest(root):
    print("| object | cell | variant | images | nearest label (count) | median distance (mm) "
          "| within 100 mm |")
    print("| --- | --- | --- | ---: | --- | ---: | ---: |")
    for variant in ("unmeasurable-area", "unmeasurable-area-box-bottom-candidates"):
        dets = detections(root, variant)
        for sid, folder, obj, row, col in scenes(root):
            near = nearest(root, sid, folder, dets)
            labels = collections.Counter(n[1] if n else "none" for n in near)
            dist = [n[0] for n in near if n]
            within = sum(1 for n in near if n and n[0] <= 100.0)
            top = ", ".join(f"{k} {v}" for k, v in labels.most_common())
            print(f"| {obj} | {ROWS[row]} {COLS[col]} | {variant} | {len(near)} | {top} | "
                  f"{fmt(statistics.median(dist) if dist else None)} | {within} |")


def section_margin(root):
    dets = detections(root, "unmeasurable-area")
    print("| cell | images | matched (<= 100 mm) | median \\|g - mu\\| / sigma | 10th percentile "
          "| glass pixels without depth (image 0) | label and cap pixels with depth (image 0) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for sid, folder, obj, row, col in scenes(root):
        if obj != "labelled_bottle":
            continue
        near = nearest(root, sid, folder, dets)
        margins = []
        for n in near:
            if not n or n[0] > 100.0 or n[1] not in ("opaque", "partly_transparent"):
                continue
            likelihood = n[2] if n[1] == "opaque" else 1.0 - n[2]
            # L = 0 in double precision: beyond ~38 sigma.
            margins.append(math.sqrt(-2.0 * math.log(likelihood)) if likelihood > 0 else math.inf)
        # Depth of the glass (material 1) and the label (material 0 on the object) in image 0.
        material = read_png(f"{folder}/material/000000.png")
        depth = read_png(f"{folder}/depth/000000.png")
        glass = [depth[v][u] for v in range(len(material)) for u in range(len(material[0]))
                 if material[v][u] == 1]
        label = [depth[v][u] for v in range(len(material)) for u in range(len(material[0]))
                 if material[v][u] == 0]
        margins.sort()
        p10 = margins[len(margins) // 10] if margins else None
        glass_lost = sum(1 for z in glass if z == 0) / len(glass) if glass else None
        label_kept = sum(1 for z in label if z > 0) / len(label) if label else None
        print(f"| {ROWS[row]} {COLS[col]} | {len(near)} | {len(margins)} | "
              f"{fmt(statistics.median(margins) if margins else None, 1)} | {fmt(p10, 1)} | "
              f"{fmt(glass_lost, 3)} ({len(glass)} px) | {fmt(label_kept, 3)} ({len(label)} px) |")


def section_scan(root):
    print(f"| object | cell | images | invalid run left of the box, centre row (px, median) | "
          f"runs > {SCAN_LIMIT_PX} px | reasons along the run (image 0) | base row invalid to the "
          "image border |")
    print("| --- | --- | ---: | ---: | ---: | --- | ---: |")
    for sid, folder, obj, row, col in scenes(root):
        info = json.load(open(f"{folder}/scene_gt_info.json"))
        runs, base_border, reasons = [], 0, collections.Counter()
        for im in sorted(info, key=int)[::5]:
            x, y, w, h = info[im][0]["bbox_visib"]
            v = y + h // 2
            depth = read_png(f"{folder}/depth/{int(im):06d}.png")[v]
            # The invalid run left of the object's visible box on the row of its centre.
            run, k = 0, x - 1
            while k >= 0 and depth[k] == 0:
                run += 1
                k -= 1
            runs.append(run)
            # The box's lowest row (the base, where a transparent candidate meets the table).
            base = read_png(f"{folder}/depth/{int(im):06d}.png")[y + h - 1]
            j = x - 1
            while j >= 0 and base[j] == 0:
                j -= 1
            base_border += j < 0
            if im == "0":
                fail = read_png(f"{folder}/fail_reason/000000.png")[v]
                reasons.update(REASONS.get(fail[j], str(fail[j])) for j in range(k + 1, x))
        top = ", ".join(f"{k} {n}" for k, n in reasons.most_common())
        print(f"| {obj} | {ROWS[row]} {COLS[col]} | {len(runs)} | {statistics.median(runs):.0f} | "
              f"{sum(1 for r in runs if r > SCAN_LIMIT_PX)} | {top} | {base_border} |")


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in ("nearest", "margin", "scan"):
        sys.exit(__doc__)
    {"nearest": section_nearest, "margin": section_margin, "scan": section_scan}[sys.argv[2]](
        sys.argv[1])


if __name__ == "__main__":
    main()
