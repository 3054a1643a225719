#!/usr/bin/env bash
# Depth model A against model B (sensor.depth_model: b, depth_model_b.h) on the two scenes that
# imitate the real frames (docs/realism.md): renders scenarios/scenes/d435_bottles.yaml and
# kinect_glasses.yaml (all their frames) under each model into OUT and prints `glassbench inspect`'s
# SENSORS.md statistic over the transparent-surface pixels per frame, then pooled over the frames
# (fractions weighted by pixels; "behind" by the pixels with depth; the median error as the median
# of the frames' medians). The tables of docs/realism.md, "Depth model B", are this output.
#   scripts/realism_model_b.sh OUT [FRAMES]    (FRAMES: 0 = the scenes' own; RGB at 1 spp)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ]; then
  echo "usage: scripts/realism_model_b.sh OUT [FRAMES]" >&2
  exit 2
fi
out=$1 frames=${2:-0}
mkdir -p "$out"
program=./build/glassbench
for scene in d435_bottles kinect_glasses; do
  for model in a b; do
    yaml="$out/${scene}_$model.yaml"
    # The scene file with depth_model added to its one-line sensor map.
    sed "s/^sensor: {\(.*\)}$/sensor: {\1, depth_model: $model}/" "scenarios/scenes/$scene.yaml" > "$yaml"
    grep -q "depth_model: $model" "$yaml" || { echo "no one-line sensor map in $scene.yaml" >&2; exit 2; }
    "$program" render "$yaml" --out "$out/${scene}_$model" --frames "$frames" --spp 1 --quiet >/dev/null
    "$program" inspect "$out/${scene}_$model" > "$out/${scene}_$model.inspect.txt"
    echo "== $scene, model $model"
    awk '
      /valid_depth  camera/ { frames = 1; next }
      frames && NF >= 6 && $1 ~ /^[0-9]+$/ { valid[$1] = $4; next }
      frames && NF < 6 { frames = 0 }
      /transparent-surface depth \(pixels/ { frames = 0; glass = 1; next }
      glass && $1 == "im_id" { next }
      glass && NF >= 10 && $1 ~ /^[0-9]+$/ {
        printf "frame %s: pixels %d, missing or >1 cm wrong %.3f, missing %.3f, median error %.2f cm, behind %.3f, frame valid depth %.3f\n", $1, $2, $3, $4, $5, $6, valid[$1]
        n += $2; wrong += $2 * $3; missing += $2 * $4; with = $2 * (1 - $4); w += with; behind += with * $6
        medians[++m] = $5; fv += valid[$1]; next
      }
      glass && NF < 10 { glass = 0 }
      END {
        for (i = 2; i <= m; ++i) for (j = i; j > 1 && medians[j - 1] > medians[j]; --j) {
          t = medians[j]; medians[j] = medians[j - 1]; medians[j - 1] = t
        }
        median = m % 2 ? medians[(m + 1) / 2] : 0.5 * (medians[m / 2] + medians[m / 2 + 1])
        printf "pooled (%d frames): missing or >1 cm wrong %.3f, missing %.3f, median of medians %.2f cm, behind %.3f, frame valid depth %.3f\n", m, wrong / n, missing / n, median, behind / w, fv / m
      }' "$out/${scene}_$model.inspect.txt"
  done
done
