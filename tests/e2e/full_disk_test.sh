#!/usr/bin/env bash
# A full disk (docs/reliability.md): the smoke suite run into a small tmpfs must stop with exit 2 and
# a message naming the file and "No space left on device", leave no temporary or half-written file,
# and, once there is room, resume to the results.json of a run that had room from the start. Twice:
# the disk full during rendering and during a later stage. Needs root (mount); skipped (77) where
# a tmpfs cannot be mounted.
#   full_disk_test.sh GLASSBENCH SUITE WORK
set -u
gb=$1 suite=$2 work=$3
if [ "$(id -u)" != 0 ]; then echo "skipped: mounting a tmpfs needs root"; exit 77; fi
rm -rf "$work"
mkdir -p "$work/disk"
if ! mount -t tmpfs -o size=64k tmpfs "$work/disk" 2>/dev/null; then
  echo "skipped: cannot mount a tmpfs here"
  exit 77
fi
trap 'umount "$work/disk" 2>/dev/null' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$gb" run "$suite" --out "$work/reference" --quiet >"$work/reference.log" 2>&1 ||
  fail "the reference run failed: $(tail -3 "$work/reference.log")"
need_kb=$(du -sk --apparent-size "$work/reference" | cut -f1)
echo "reference run: ${need_kb} KiB"

for percent in 30 92; do
  umount "$work/disk"
  mount -t tmpfs -o size=$((need_kb * percent / 100))k tmpfs "$work/disk" || fail "mount"
  run=$work/disk/run
  "$gb" run "$suite" --out "$run" --quiet >"$work/full.log" 2>&1
  code=$?
  message=$(grep -v '^\s*$' "$work/full.log" | tail -1)
  echo "disk of ${percent} %: exit $code: $message"
  [ "$code" = 2 ] || fail "exit $code on a full disk (expected 2): $(tail -5 "$work/full.log")"
  grep -q "No space left on device" "$work/full.log" || fail "the message does not say the disk is full"
  grep -q "$run/" "$work/full.log" || fail "the message does not name the file"
  leftovers=$(find "$run" -name '*.tmp.*' | head -3)
  [ -z "$leftovers" ] || fail "temporary files left: $leftovers"
  # Every image that is there is whole (atomic writes): inspect reads each file it lists.
  if [ -f "$run/dataset/camera.json" ]; then
    "$gb" inspect "$run/dataset" >"$work/inspect.log" 2>&1
    code=$?
    [ "$code" = 0 ] || [ "$code" = 2 ] || fail "inspect of the partial dataset: exit $code"
  fi
  # Room again: the run resumes to the reference's results.
  mount -o remount,size=$((need_kb * 3))k "$work/disk" || fail "remount"
  "$gb" run "$suite" --out "$run" --quiet >"$work/resume.log" 2>&1 ||
    fail "the resumed run failed: $(tail -5 "$work/resume.log")"
  cmp -s "$run/results.json" "$work/reference/results.json" ||
    fail "results.json after the resume differs from the reference"
  echo "disk of ${percent} %: resumed to the reference's results.json"
  rm -rf "$run"
done
echo "PASS"
