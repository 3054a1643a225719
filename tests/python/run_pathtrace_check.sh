#!/usr/bin/env bash
# ctest pathtrace_check (label pathtrace; registered only when `blender` was found at configure
# time): exports scenarios/scenes/pathtrace_check.yaml as glTF, renders it with glassbench (16 spp)
# and with Blender Cycles (16 spp, direct light: the like-for-like setting of docs/pathtrace.md)
# and compares them (scripts/pathtrace_compare.py): the glass silhouettes must agree (IoU >= 0.9),
# the exposure within 15 % and the edges' gradients correlate (>= 0.6; 0.95 against 1024 spp,
# docs/pathtrace.md). About 30 s. Exit 77 (skipped) without blender, numpy or cv2.
set -euo pipefail
glassbench=$1
out=$2
blender=${3:-blender}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/find_python.sh"
if ! command -v "$blender" >/dev/null 2>&1; then
  echo "blender is missing: skipped"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
scene=$root/scenarios/scenes/pathtrace_check.yaml
"$glassbench" scene export-gltf "$scene" "$out/scene.gltf" >/dev/null
"$glassbench" render "$scene" --out "$out/glassbench" --spp 16 --jobs 2 --quiet >/dev/null
"$blender" -b --factory-startup -P "$root/scripts/pathtrace_check.py" -- "$out/scene.gltf" \
  "$out/cycles" --spp 16 --seed 2 --diffuse-bounces 0 >"$out/blender.log" 2>&1 || {
  tail -20 "$out/blender.log"
  exit 1
}
"$python" "$root/scripts/pathtrace_compare.py" "$out/glassbench/test/000001" "$out/cycles" \
  --json "$out/figures.json" --min-iou 0.9 --max-exposure-error 0.15 --min-edge-corr 0.6
