#!/usr/bin/env bash
# ctest bop_python_reader: renders tests/python/bop_reader_scene.yaml with glassbench and reads the
# dataset with the independent reader bop_reader.py (Debian's python3-numpy and python3-opencv).
# Exit 77 (ctest: skipped) when python3 lacks numpy or cv2.
set -euo pipefail
glassbench=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
# Debian's interpreter (its python3-numpy and python3-opencv), not one a version manager put first.
python=python3
if [ -x /usr/bin/python3 ]; then python=/usr/bin/python3; fi
if ! "$python" -c 'import numpy, cv2' 2>/dev/null; then
  echo "python3 with numpy and cv2 (python3-numpy, python3-opencv) is missing: skipped"
  exit 77
fi
rm -rf "$out"
"$glassbench" render "$here/bop_reader_scene.yaml" --out "$out" --threads 2 >/dev/null 2>&1
"$python" "$here/bop_reader.py" "$out"
