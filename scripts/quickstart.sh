#!/usr/bin/env bash
# The README's first command: installs the dependencies (Debian 12, as root), builds glassbench, and runs the
# most complete job that exists so far (the suite runner lands with issue 6):
#   1. exports the object library as a BOP models folder (out/quickstart/library), and inspects it;
#   2. renders two frames of glasses seen by a simulated Kinect v1 (out/quickstart/sim_kinect, with contact
#      sheets in preview/) and inspects them (valid depth, the depth statistic on glass);
#   3. runs the lysenkov2012 pose engine on four simulated Kinect frames of a glass (papers/000's setting),
#      evaluates it and writes its report beside the paper's Fig. 8 (out/quickstart/lysenkov_eval/report/),
#      with overlays of the fitted silhouettes (out/quickstart/lysenkov_overlays/);
#   4. inspects the real LM-O sample in ../shared/data/real (a real BOP dataset: poses, depth, models);
#   5. evaluates the LM-O ground truth given as a method's estimates (`glassbench oracle`: every score must be
#      perfect, a check of the evaluation itself) and writes its report (out/quickstart/oracle_eval/report/).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
./scripts/build.sh

out=out/quickstart
mkdir -p "$out"
./build/glassbench models list | tee "$out/models_list.txt"
./build/glassbench models export "$out/library"
./build/glassbench inspect "$out/library" | tee "$out/library_inspect.txt"
./build/glassbench render scenarios/scenes/kinect_glasses.yaml --out "$out/sim_kinect" --frames 2 --preview
./build/glassbench inspect "$out/sim_kinect" | tee "$out/sim_kinect_inspect.txt"
./build/glassbench render scenarios/scenes/lysenkov2012/pose_glass.yaml --out "$out/sim_glass" --frames 4
./build/glassbench estimate --dataset "$out/sim_glass" --variant lysenkov2012 \
  --out "$out/lysenkov2012_sim-test.csv" --overlays "$out/lysenkov_overlays"
./build/glassbench evaluate --dataset "$out/sim_glass" --results "$out/lysenkov2012_sim-test.csv" \
  --out "$out/lysenkov_eval"
./build/glassbench report "$out/lysenkov_eval" --reference papers/000/fig8
lmo=../shared/data/real/lmo_bop_scene2_im3
if [ -d "$lmo" ]; then
  ./build/glassbench inspect "$lmo" | tee "$out/lmo_inspect.txt"
  ./build/glassbench inspect "$lmo" --json > "$out/lmo_inspect.json"
  ./build/glassbench oracle --dataset "$lmo" --out "$out/oracle_lmo-test.csv"
  ./build/glassbench evaluate --dataset "$lmo" --results "$out/oracle_lmo-test.csv" --out "$out/oracle_eval"
  ./build/glassbench report "$out/oracle_eval" --reference papers/000/fig8
else
  echo "quickstart: $lmo not found (the shared data lies beside the repository); skipped the LM-O steps"
fi
echo
echo "quickstart: done. In $out/: models_list.txt, library/ (BOP models), sim_kinect/ (a rendered dataset,"
echo "            contact sheets in sim_kinect/preview/), lysenkov_eval/report/report.html (the pose engine on"
echo "            simulated frames), lmo_inspect.txt, oracle_eval/report/report.html"
