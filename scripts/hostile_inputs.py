#!/usr/bin/env python3
"""A hostile-input campaign against the glassbench CLI (issue 23): seeded mutations of every file kind
glassbench reads (dataset JSON, PLY / glTF / GLB models, PNG and EXR images, results and evaluation
CSVs, scene and suite YAML, paths that are FIFOs, devices, folders and links), each read by the commands
that read it (inspect, estimate, evaluate, report, render, validate, run), each run under a time limit and an
address-space limit, classified as

  clean      exit 0, 1 or 2, and an exit-2 message that names the mutated file (or its folder)
  unnamed    exit 2 with a message that names no file
  internal   exit 3 (an internal error: a bug)
  crash      killed by a signal (abort, segfault)
  hang       ran past the time limit
  outside    wrote into the working folder it was started in (outputs go under --out only)

Usage: scripts/hostile_inputs.py [--glassbench build/glassbench] [--cases 300] [--seed 1]
       [--timeout 20] [--memory-gb 8] [--jobs 2] [--keep DIR] [--json OUT.json]
Exit status 0 when every case is clean, 1 otherwise (the failing cases are listed with their commands
and messages; --keep keeps their inputs for replay). Python 3 standard library only.
"""

import argparse
import concurrent.futures
import json
import os
import random
import re
import resource
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SCENE = """objects: [glass, cereal_box]
frames: 2
sensor: {preset: kinect_v1, resolution: [160, 120]}
"""

SUITE = """suite: hostile
sensor: {preset: kinect_v1, resolution: [160, 120]}
scenes:
  - name: one
    objects: [glass]
    frames: 1
variants: [lysenkov2012]
reports: {formats: [json]}
expectations:
  - variant: lysenkov2012
    metric: success_rate
    at_least: 0.0
"""

PLY = """ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
0.05 0 0
0 0.05 0
0 0 0.05
3 0 2 1
3 0 1 3
3 1 2 3
3 2 0 3
"""

HOSTILE_NUMBERS = ["1e999", "-1e999", "NaN", "nan", "-1", "0", "1e20", "-0", "18446744073709551616",
                   "9223372036854775807", "2147483648", "0.5", "\"x\"", "null", "[]", "{}", "true"]
HOSTILE_TEXT = ["", "\xff", "\x00", "../../x", "a" * 5000, "é", "\ud7ff", "%s%n", "\\", "\""]


def run(glassbench, args, cwd, timeout, memory_gb):
    def limit():
        size = int(memory_gb * (1 << 30))
        resource.setrlimit(resource.RLIMIT_AS, (size, size))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    try:
        p = subprocess.run([glassbench] + args, cwd=cwd, capture_output=True, timeout=timeout,
                           preexec_fn=limit, env=dict(os.environ, GLASSBENCH_ABORT_ON_CHECK="0"))
        return p.returncode, (p.stdout + p.stderr).decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        return None, ""


def gltf_json(buffer_uri, byte_length):
    """The tetrahedron of PLY as glTF 2.0: one mesh, float positions, uint16 indices, in metres."""
    return {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [dict({"byteLength": byte_length}, **({"uri": buffer_uri} if buffer_uri else {}))],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                       "min": [0, 0, 0], "max": [0.05, 0.05, 0.05]},
                      {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}]}


def tetra_buffer():
    import struct
    positions = [0, 0, 0, 0.05, 0, 0, 0, 0.05, 0, 0, 0, 0.05]
    faces = [0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3]
    return struct.pack("<12f", *positions) + struct.pack("<12H", *faces)


def gltf_text():
    import base64
    data = tetra_buffer()
    uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    return json.dumps(gltf_json(uri, len(data)), indent=1)


def glb_bytes():
    import struct
    data = tetra_buffer()
    text = json.dumps(gltf_json(None, len(data))).encode()
    text += b" " * (-len(text) % 4)
    data += b"\0" * (-len(data) % 4)
    chunks = (struct.pack("<II", len(text), 0x4E4F534A) + text +
              struct.pack("<II", len(data), 0x004E4942) + data)
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def mutate_text(rng, text):
    """One structural or byte-level mutation of a text file."""
    kind = rng.randrange(9)
    if kind == 0 and text:  # truncate
        return text[:rng.randrange(len(text))]
    if kind == 1:  # a number replaced by a hostile one
        numbers = list(re.finditer(r"-?\d+(\.\d+)?([eE][-+]?\d+)?", text))
        if numbers:
            m = rng.choice(numbers)
            return text[:m.start()] + rng.choice(HOSTILE_NUMBERS) + text[m.end():]
    if kind == 2:  # a string or word replaced by hostile text
        words = list(re.finditer(r"[A-Za-z_]{2,}", text))
        if words:
            m = rng.choice(words)
            return text[:m.start()] + rng.choice(HOSTILE_TEXT) + text[m.end():]
    if kind == 3 and text:  # a byte flipped
        i = rng.randrange(len(text))
        return text[:i] + chr(rng.randrange(256)) + text[i + 1:]
    if kind == 4:  # a line deleted
        lines = text.split("\n")
        if len(lines) > 1:
            del lines[rng.randrange(len(lines))]
            return "\n".join(lines)
    if kind == 5:  # a line repeated many times
        lines = text.split("\n")
        i = rng.randrange(len(lines))
        return "\n".join(lines[:i] + [lines[i]] * rng.choice([2, 100, 5000]) + lines[i:])
    if kind == 6:  # deep nesting
        depth = rng.choice([100, 1000, 20000])
        i = rng.randrange(len(text) + 1)
        opener, closer = rng.choice([("[", "]"), ("{\"a\": ", "}")])
        return text[:i] + opener * depth + "1" + closer * depth + text[i:]
    if kind == 7:  # brackets and quotes
        i = rng.randrange(len(text) + 1)
        return text[:i] + rng.choice(["[", "]", "{", "}", "\"", ":", ",", "\n- ", "? [a]\n: 1\n"]) + text[i:]
    return text + rng.choice(["\n", "\x00", "garbage", "\n" + text])


def mutate_bytes(rng, data):
    data = bytearray(data)
    for _ in range(rng.choice([1, 4, 32])):
        if not data:
            break
        kind = rng.randrange(3)
        i = rng.randrange(len(data))
        if kind == 0:
            data[i] = rng.randrange(256)
        elif kind == 1:
            del data[i:i + rng.randrange(1, 64)]
        else:
            data[i:i] = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 16)))
    if rng.random() < 0.2:
        data = data[:rng.randrange(len(data) + 1)]
    return bytes(data)


def special_path(rng, case_dir, name):
    """A path that is not a plain file: a FIFO, a device, a folder, a dangling or looping link."""
    path = case_dir / name
    kind = rng.randrange(5)
    if kind == 0:
        os.mkfifo(path)
    elif kind == 1:
        os.symlink("/dev/zero", path)
    elif kind == 2:
        path.mkdir()
    elif kind == 3:
        os.symlink(case_dir / "nowhere", path)
    else:
        os.symlink(path, path)
    return path


class Campaign:
    def __init__(self, args):
        self.args = args
        self.glassbench = str(Path(args.glassbench).resolve())
        self.work = Path(tempfile.mkdtemp(prefix="glassbench-hostile-"))
        self.base = self.work / "base"
        self.base.mkdir()

    def gb(self, args, cwd=None):
        return run(self.glassbench, args, cwd or self.base, self.args.timeout * 10, self.args.memory_gb)

    def prepare(self):
        """A small dataset, its oracle results and evaluation folder: the files to mutate."""
        (self.base / "scene.yaml").write_text(SCENE)
        (self.base / "suite.yaml").write_text(SUITE)
        (self.base / "tetra.ply").write_text(PLY)
        (self.base / "tetra.gltf").write_text(gltf_text())
        (self.base / "tetra.glb").write_bytes(glb_bytes())
        for ext in ("ply", "gltf", "glb"):
            (self.base / ("model_scene_%s.yaml" % ext)).write_text(
                "models:\n  - name: tetra\n    file: tetra.%s\nobjects: [tetra]\nframes: 1\n"
                "sensor: {preset: kinect_v1, resolution: [160, 120]}\n" % ext)
        steps = [["render", "scene.yaml", "--out", "data", "--spp", "1", "--quiet"],
                 ["oracle", "--dataset", "data", "--out", "oracle_data-test.csv", "--noise", "0.01"],
                 ["evaluate", "--dataset", "data", "--results", "oracle_data-test.csv", "--out", "eval"]]
        for step in steps:
            code, output = self.gb(step)
            if code != 0:
                sys.exit("preparing the campaign failed: glassbench " + " ".join(step) + "\n" + output)

    def targets(self):
        """(file relative to a case folder, kind, the command that reads it)."""
        data_files = sorted(str(p.relative_to(self.base)) for p in (self.base / "data").rglob("*")
                            if p.is_file() and p.suffix in (".json", ".png", ".ply", ".exr"))
        eval_files = sorted(str(p.relative_to(self.base)) for p in (self.base / "eval").rglob("*")
                            if p.is_file())
        out = []
        evaluate = ["evaluate", "--dataset", "data", "--results", "oracle_data-test.csv", "--out", "OUT"]
        for f in data_files:
            kind = "bytes" if f.endswith((".png", ".exr")) or (f.endswith(".ply") and
                                                              "models_eval" not in f) else "text"
            if "/test/" not in f:
                out.append((f, kind, evaluate))
                continue
            out.append((f, kind, ["inspect", "data"]))
            # The engine's read path: the observation, and the oracle inputs that name ground truth.
            variant = ("depth_icp/oracle-ideal-depth" if "/depth_gt/" in f else
                       "xu2020/oracle-mask-oracle-normals" if "/normals/" in f else "depth_icp")
            out.append((f, kind, ["estimate", "--dataset", "data", "--variant", variant, "--quiet",
                                  "--out", "OUT.csv"]))
        for f in eval_files:
            out.append((f, "text", ["report", "eval", "--out", "OUT"]))
        out.append(("oracle_data-test.csv", "text",
                    ["evaluate", "--dataset", "data", "--results", "oracle_data-test.csv", "--out", "OUT"]))
        out.append(("scene.yaml", "text", ["render", "scene.yaml", "--out", "OUT", "--spp", "1", "--quiet"]))
        out.append(("suite.yaml", "text", ["validate", "suite.yaml"]))
        out.append(("suite.yaml", "text", ["run", "suite.yaml", "--out", "OUT", "--quiet"]))
        for name, kind in (("tetra.ply", "text"), ("tetra.gltf", "text"), ("tetra.glb", "bytes")):
            ext = name.split(".")[1]
            out.append((name, kind, ["render", "model_scene_%s.yaml" % ext, "--out", "OUT", "--spp", "1",
                                     "--quiet"]))
        return out

    def one_case(self, index, target):
        rng = random.Random(self.args.seed * 1_000_003 + index)
        name, kind, command = target
        case = self.work / ("case%05d" % index)
        shutil.copytree(self.base, case, symlinks=True)
        path = case / name
        if rng.random() < 0.06:
            path.unlink()
            special_path(rng, path.parent, path.name)
            how = "special path"
        elif kind == "bytes":
            path.write_bytes(mutate_bytes(rng, path.read_bytes()))
            how = "bytes"
        else:
            text = path.read_text(encoding="utf-8", errors="surrogateescape")
            path.write_bytes(mutate_text(rng, text).encode("utf-8", "surrogateescape"))
            how = "text"
        cwd = case / "cwd"
        cwd.mkdir()
        # Names of the case folder's files and folders become their paths; OUT a fresh folder.
        args = [str(case / "out") if a == "OUT" else str(case / "out.csv") if a == "OUT.csv" else
                str(case / a) if os.path.lexists(case / a) else a for a in command]
        timeout = self.args.timeout * (3 if command[0] == "run" else 1)
        code, output = run(self.glassbench, args, cwd, timeout, self.args.memory_gb)
        if code is None:
            verdict = "hang"
        elif code < 0:
            verdict = "crash"
        elif code == 3:
            verdict = "internal"
        elif any(cwd.iterdir()):
            verdict = "outside"
        elif code == 2 and not (path.name in output or path.parent.name in output or
                                str(case) in output):
            verdict = "unnamed"
        else:
            verdict = "clean"
        if verdict == "clean" and not self.args.keep:
            shutil.rmtree(case, ignore_errors=True)
        return {"case": index, "file": name, "mutation": how, "verdict": verdict, "exit": code,
                "command": ["glassbench"] + args, "message": output.strip().splitlines()[-3:]}

    def run(self):
        self.prepare()
        targets = self.targets()
        picks = [(i, targets[random.Random(self.args.seed + i).randrange(len(targets))])
                 for i in range(self.args.cases)]
        results = []
        with concurrent.futures.ThreadPoolExecutor(self.args.jobs) as pool:
            futures = [pool.submit(self.one_case, i, t) for i, t in picks]
            for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
                results.append(f.result())
                if sys.stderr.isatty():
                    print("\r%d/%d cases" % (n, len(futures)), end="", file=sys.stderr)
        if sys.stderr.isatty():
            print(file=sys.stderr)
        results.sort(key=lambda r: r["case"])
        return results


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--glassbench", default="build/glassbench")
    parser.add_argument("--cases", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds per case")
    parser.add_argument("--memory-gb", type=float, default=8.0, help="address-space limit per case")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--keep", action="store_true", help="keep every case folder (else only failures)")
    parser.add_argument("--json", help="write every case's outcome here")
    args = parser.parse_args()
    campaign = Campaign(args)
    results = campaign.run()
    counts = {}
    for r in results:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    print("%d cases in %s: %s" % (len(results), campaign.work,
                                  ", ".join("%s %d" % kv for kv in sorted(counts.items()))))
    for r in results:
        if r["verdict"] != "clean":
            print("%s: case %d (%s of %s): %s\n    %s" % (r["verdict"], r["case"], r["mutation"], r["file"],
                                                      " ".join(r["command"]), " | ".join(r["message"])))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    bad = len(results) - counts.get("clean", 0)
    if bad == 0 and not args.keep:
        shutil.rmtree(campaign.work, ignore_errors=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
