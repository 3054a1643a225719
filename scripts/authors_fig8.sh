#!/usr/bin/env bash
# papers/000 Fig. 8's protocol for an external detector that takes --scenes and --objects (as
# tools/transparent_objects/bop_driver does): each object's pose estimated with that object's model
# alone. The object of each scene is read from its scene_gt.json by this script (oracle identity:
# the protocol of Fig. 8, "pose given the object"); the detector is only told which model to train.
# One results CSV for all scenes, as `glassbench evaluate` reads it.
#
#   scripts/authors_fig8.sh DRIVER DATASET MODELS OUT.csv [DRIVER OPTIONS...]
#   scripts/authors_fig8.sh tools/transparent_objects/build/bop_driver RUN/dataset \
#       RUN/dataset/captured/models authors-fig8_glassbench-test.csv --first-images 20 --threads 2
set -euo pipefail
if [[ $# -lt 4 ]]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
driver=$1 dataset=$2 models=$3 out=$4
shift 4
[[ -x $driver ]] || { echo "authors_fig8.sh: $driver: not an executable" >&2; exit 2; }
[[ -d $dataset/test ]] || { echo "authors_fig8.sh: $dataset/test: no such folder" >&2; exit 2; }
parts=$(mktemp -d)
trap 'rm -rf "$parts"' EXIT
for scene in "$dataset"/test/[0-9]*/; do
  scene_id=$((10#$(basename "$scene")))
  obj_id=$(python3 -c 'import json, sys
gt = json.load(open(sys.argv[1]))
ids = {p["obj_id"] for poses in gt.values() for p in poses}
if len(ids) != 1: sys.exit(f"{sys.argv[1]}: {len(ids)} objects; Fig. 8 scenes hold one")
print(ids.pop())' "$scene/scene_gt.json")
  echo "authors_fig8.sh: scene $scene_id with obj_$obj_id's model alone" >&2
  "$driver" --dataset "$dataset" --models "$models" --scenes "$scene_id" --objects "$obj_id" \
    --out "$parts/$scene_id.csv" "$@"
done
{
  echo "scene_id,im_id,obj_id,score,R,t,time"
  for part in $(ls "$parts"/*.csv | sort -V); do tail -n +2 "$part"; done
} > "$out"
echo "authors_fig8.sh: wrote $out" >&2
