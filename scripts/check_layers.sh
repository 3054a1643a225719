#!/usr/bin/env bash
# The layer rules DESIGN.md states, checked on the sources (ctest runs it as `layer_check`). The
# CMake links already make most of them compile errors (the engine's include path holds neither the
# simulator's, the reports' nor the ground-truth target's headers); this catches what a link cannot:
#   - the engine names no ground truth, not even the BOP annotation file types and their readers
#     (scene_gt.json, SceneGt, GtPose, ReadSceneGtInfo, ...) or the loaders of the ground-truth target
#     (LoadSceneAnnotations, AnnotatedDataset), and includes none of its headers;
#   - no Lysenkov type or function (LysenkovOptions, Lysenkov2012Estimator, ...) outside the
#     lysenkov2012 method's folder in engine/ and scenarios/, but for its one registration line;
#   - every method folder is named in engine/src/builtin_methods.cc (that each is registered, the
#     unit test Registry.EveryMethodFolderIsARegisteredMethod checks).
set -euo pipefail
cd "$(dirname "$0")/.."
fail=0
report() { echo "layer_check: $1"; fail=1; }

# SceneGt also catches SceneGtInfo, ReadSceneGt, WriteSceneGt, ReadSceneGtInfo, WriteSceneGtInfo.
if hits=$(grep -rnE 'GroundTruth|GtInstance|GtPose|SceneGt|GtInfo|scene_gt|gt_info|mask_visib/|SceneAnnotations|AnnotatedDataset|DatasetWriter' \
            --include='*.h' --include='*.cc' engine); then
  report "the engine names ground truth:"; echo "$hits"
fi
# The ground-truth target's headers (datasets/ground_truth/include): the engine's include path
# does not hold them, and no engine source names them.
gt_headers=$(cd datasets/ground_truth/include && find glassbench -name '*.h' | sed 's/[.]/[.]/g' | paste -sd'|')
if hits=$(grep -rnE "#include \"($gt_headers)\"" --include='*.h' --include='*.cc' engine); then
  report "the engine includes a header of the ground-truth target:"; echo "$hits"
fi
if hits=$(grep -rnE '#include "glassbench/(simulator|reports|scenarios)/' --include='*.h' --include='*.cc' engine); then
  report "the engine includes another module:"; echo "$hits"
fi
if hits=$(grep -rnE 'Lysenkov[A-Z0-9]' --include='*.h' --include='*.cc' engine scenarios |
           grep -v '^engine/methods/lysenkov2012/' | grep -v '^engine/src/builtin_methods.cc:.*Lysenkov2012Method()'); then
  report "a Lysenkov name outside engine/methods/lysenkov2012/:"; echo "$hits"
fi
for dir in engine/methods/*/; do
  name=$(basename "$dir")
  if ! grep -q "methods/$name/" engine/src/builtin_methods.cc; then
    report "engine/methods/$name is not registered in engine/src/builtin_methods.cc"
  fi
done
[ $fail -eq 0 ] && echo "layer_check: the engine sees no ground truth and no other module; every method is registered"
exit $fail
