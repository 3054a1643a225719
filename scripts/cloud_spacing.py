#!/usr/bin/env python3
"""Point-cloud statistics of PLY models (the WG sample's trainObject_*.ply, papers/000's own
captured models), to compare with `glassbench models capture --points N` (docs/realism.md,
"Acquisition realism"): the number of points, each point's distance to its nearest other point
(p10 / p50 / p90, mm), the extent along z (mm), the points within 4 mm of the lowest one that lie
inside half the largest radius about the z axis (a closed base has them, an open one does not) and
the share of normals pointing away from that axis.

Usage: scripts/cloud_spacing.py FILE.ply [FILE.ply ...]   (ASCII or binary little-endian; Debian's
       python3, no other package)
"""
import math
import struct
import sys


def read_ply(path):
    """Vertex rows (x, y, z[, nx, ny, nz]) in metres of an ASCII or binary little-endian PLY file
    (millimetres, as BOP models are, when the extent exceeds 10)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if end < 0:
        sys.exit(f"{path}: no end_header (not a PLY file?)")
    header = data[:end].decode("ascii", errors="replace").split("\n")
    body = data[end + len("end_header\n"):]
    count, props, element = None, [], None
    for line in header:
        words = line.split()
        if words[:1] == ["element"]:
            element = words[1]
            if element == "vertex":
                count = int(words[2])
        elif words[:1] == ["property"] and element == "vertex":
            props.append((words[1], words[-1]))
    if count is None:
        sys.exit(f"{path}: no vertex element")
    names = [n for _, n in props]
    wanted = [names.index(n) for n in ("x", "y", "z", "nx", "ny", "nz") if n in names]
    if any(l.startswith("format ascii") for l in header):
        rows = [[float(x) for x in l.split()] for l in body.decode("ascii").split("\n")[:count]]
    elif any(l.startswith("format binary_little_endian") for l in header):
        codes = {"float": "f", "float32": "f", "double": "d", "uchar": "B", "uint8": "B",
                 "int": "i", "int32": "i", "uint": "I", "uint32": "I"}
        try:
            fmt = "<" + "".join(codes[t] for t, _ in props)
        except KeyError as e:
            sys.exit(f"{path}: vertex property type {e} not read here")
        size = struct.calcsize(fmt)
        rows = [list(struct.unpack_from(fmt, body, i * size)) for i in range(count)]
    else:
        sys.exit(f"{path}: only ASCII and binary little-endian PLY are read here")
    rows = [[r[i] for i in wanted] for r in rows]
    if max(abs(v) for r in rows for v in r[:3]) > 10.0:
        for r in rows:
            r[:3] = [v * 1e-3 for v in r[:3]]
    return rows


def percentile(values, q):
    v = sorted(values)
    return v[int(q * (len(v) - 1))]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("file                      points  spacing_mm p10/p50/p90  height_mm  inner base points  "
          "normals outward")
    for path in sys.argv[1:]:
        pts = read_ply(path)
        xyz = [p[:3] for p in pts]
        nearest = []
        for i, p in enumerate(xyz):
            best = math.inf
            for j, q in enumerate(xyz):
                if i != j:
                    best = min(best, (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2)
            nearest.append(math.sqrt(best) * 1e3)
        cx = sum(p[0] for p in xyz) / len(xyz)
        cy = sum(p[1] for p in xyz) / len(xyz)
        radius = [math.hypot(p[0] - cx, p[1] - cy) for p in xyz]
        low = min(p[2] for p in xyz)
        inner = sum(1 for p, r in zip(xyz, radius) if p[2] < low + 0.004 and r < 0.5 * max(radius))
        outward = [((p[0] - cx) * p[3] + (p[1] - cy) * p[4]) > 0 for p, r in zip(pts, radius)
                   if len(p) >= 6 and r > 0.01]
        share = f"{sum(outward) / len(outward):.2f}" if outward else "no normals"
        height = (max(p[2] for p in xyz) - low) * 1e3
        print(f"{path.split('/')[-1]:<26}{len(xyz):<8}{percentile(nearest, 0.1):.2f} / "
              f"{percentile(nearest, 0.5):.2f} / {percentile(nearest, 0.9):<9.2f}{height:<11.1f}"
              f"{inner:<19}{share}")


if __name__ == "__main__":
    main()
