# Sourced by the run_*.sh ctest drivers: sets $python to Debian's interpreter (its python3-numpy and
# python3-opencv), not one a version manager put first, or exits 77 (ctest: skipped) when it lacks
# numpy or cv2.
python=python3
if [ -x /usr/bin/python3 ]; then python=/usr/bin/python3; fi
if ! "$python" -c 'import numpy, cv2' 2>/dev/null; then
  echo "python3 with numpy and cv2 (python3-numpy, python3-opencv) is missing: skipped"
  exit 77
fi
