#!/usr/bin/env bash
# scripts/subset_dataset.py and scripts/authors_fig8.sh (the authors' implementation's protocol
# helpers, docs/suites.md) on a rendered two-scene dataset, with a stand-in driver that records its
# arguments: the subset keeps the first N images of each scene (cameras, ground truth, BOP targets),
# links the rest; the Fig. 8 script runs each scene with that scene's object alone and merges the
# rows under one header; a bad driver or dataset is exit 2.
#   authors_scripts_test.sh GLASSBENCH SOURCE_DIR WORK
set -u
gb=$1 src=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
cat > "$work/suite.yaml" <<'YAML'
suite: authors_scripts
seed: 3
render: {samples_per_pixel: 1}
sensor: {preset: kinect_v1, resolution: [80, 60]}
scenes:
  - name: pose
    for_each_object: [glass, bank]
    frames: 3
variants: [lysenkov2012]
YAML
"$gb" render "$work/suite.yaml" --out "$work/run" --quiet >"$work/render.log" 2>&1 ||
  fail "render: $(tail -3 "$work/render.log")"
d=$work/run/dataset
python3 "$src/scripts/subset_dataset.py" "$d" "$work/sub" --first-images 2 2>"$work/sub.log" ||
  fail "subset: $(cat "$work/sub.log")"
python3 - "$work/sub" <<'PY' || exit 1
import json, os, sys
sub = sys.argv[1]
for scene in ("000001", "000002"):
    for name in ("scene_camera", "scene_gt", "scene_gt_info"):
        keys = sorted(json.load(open(f"{sub}/test/{scene}/{name}.json")), key=int)
        if keys != ["0", "1"]:
            sys.exit(f"FAIL: {scene}/{name}.json keeps {keys}, expected the first 2 images")
    if not os.path.islink(f"{sub}/test/{scene}/rgb"):
        sys.exit(f"FAIL: {scene}/rgb is not linked")
targets = json.load(open(f"{sub}/test_targets_bop19.json"))
if sorted((t["scene_id"], t["im_id"]) for t in targets) != [(1, 0), (1, 1), (2, 0), (2, 1)]:
    sys.exit(f"FAIL: targets {targets}")
PY
# A stand-in driver: one row per call, naming the scene and the object it was asked for.
cat > "$work/driver" <<'SH'
#!/usr/bin/env bash
while [ $# -gt 0 ]; do
  case $1 in --scenes) s=$2 ;; --objects) o=$2 ;; --out) out=$2 ;; esac; shift
done
echo "$s $o" >> "$(dirname "$0")/calls.txt"
printf 'scene_id,im_id,obj_id,score,R,t,time\n%s,0,%s,1,1 0 0 0 1 0 0 0 1,0 0 500,0.1\n' "$s" "$o" > "$out"
SH
chmod +x "$work/driver"
"$src/scripts/authors_fig8.sh" "$work/driver" "$d" "$d/models" "$work/fig8.csv" --first-images 1 \
  2>"$work/fig8.log" || fail "authors_fig8.sh: $(cat "$work/fig8.log")"
obj() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["0"][0]["obj_id"])' "$d/test/$1/scene_gt.json"; }
expected="1 $(obj 000001)
2 $(obj 000002)"
[ "$(cat "$work/calls.txt")" = "$expected" ] || fail "driver calls: $(cat "$work/calls.txt") (expected $expected)"
[ "$(head -1 "$work/fig8.csv")" = "scene_id,im_id,obj_id,score,R,t,time" ] || fail "header: $(head -1 "$work/fig8.csv")"
[ "$(wc -l < "$work/fig8.csv")" = 3 ] || fail "rows: $(cat "$work/fig8.csv")"
"$src/scripts/authors_fig8.sh" "$work/nothing" "$d" "$d/models" "$work/x.csv" 2>/dev/null
[ $? = 2 ] || fail "a missing driver is not exit 2"
"$src/scripts/authors_fig8.sh" "$work/driver" "$work/nowhere" "$d/models" "$work/x.csv" 2>/dev/null
[ $? = 2 ] || fail "a missing dataset is not exit 2"
echo "PASS"
