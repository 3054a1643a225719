#!/usr/bin/env bash
# ctest vsd_python: glassbench's VSD (vsd_dump) against the independent numpy VSD of vsd_check.py
# on the real LM-O sample image with depth (scene 2, image 3), the same renderings for both.
# Exit 77 (ctest: skipped) when python3 lacks numpy or cv2.
set -euo pipefail
vsd_dump=$1
out=$2
dataset=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/find_python.sh"
rm -rf "$out"
mkdir -p "$out"
"$vsd_dump" "$dataset" 2 3 "$out"
status=0
"$python" "$here/vsd_check.py" "$dataset" 2 3 "$out" || status=$?
rm -rf "$out"  # about 40 MB of renderings
exit $status
