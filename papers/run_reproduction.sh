#!/bin/sh
# Regenerates papers/reproduction.md and its pictures.
#   papers/run_reproduction.sh          (from the repository root; about 10 min on one core)
# Needs: the CLI built in build-l (or BUILD=dir), Debian's /usr/bin/python3 with numpy and
# matplotlib. The big intermediate files (meshes, RESULT.json) go to $WORK (default
# build-l/reproduction), not into the repository; pictures and small summaries go to
# papers/reproduction/.
set -eu
cd "$(dirname "$0")/.."
START=$(date +%s)
BUILD=${BUILD:-build-l}
WORK=${WORK:-$BUILD/reproduction}
OUT=papers/reproduction
CG="$BUILD/certgrasp"
PY=/usr/bin/python3
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" --target certgrasp_cli certgrasp_python
mkdir -p "$WORK" "$OUT"
$PY papers/make_objects.py "$WORK" > "$WORK/objects.txt"
BOX="$WORK/parallelepiped.off"
PART="$WORK/workpiece.off"
contacts() { $PY -c "import json,sys; print(','.join(map(str, json.load(open(sys.argv[1]))['grasps'][0]['contacts'])))" "$1"; }

# Starting grasps: synthesized (hard finger, m = 8, seed 1), then fixed for all runs of a figure;
# cached in $WORK (delete grasp_*.json to search again).
# (written under a temporary name first: an interrupted search leaves no cache behind)
[ -s "$WORK/grasp_box.json" ] || { "$CG" grasp --mesh "$BOX" --fingers 4 --mu 0.2 --edges 8 --restarts 8 --json -q \
    > "$WORK/grasp_box.json.tmp" && mv "$WORK/grasp_box.json.tmp" "$WORK/grasp_box.json"; }
[ -s "$WORK/grasp_part.json" ] || { "$CG" grasp --mesh "$PART" --fingers 4 --mu 0.3 --edges 8 --restarts 8 --json -q \
    > "$WORK/grasp_part.json.tmp" && mv "$WORK/grasp_part.json.tmp" "$WORK/grasp_part.json"; }
GB=$(contacts "$WORK/grasp_box.json")
GP=$(contacts "$WORK/grasp_part.json")

for rule in paper primitive; do
  # Fig. 3: mu_nom = 0.2, kappa = 2 (mu_min = 0.1), m = 8, Q_r = 0.05.
  "$CG" icr --arith exact --mesh "$BOX" --contacts "$GB" --mu 0.2 --edges 8 --qr 0.05 --kappa 2 --rule $rule \
      --out "$WORK/fig3_$rule.json" -q
  # Fig. 3 on the box scaled to 4 x 3 x 2 (same start faces).
  "$CG" icr --arith exact --mesh "$WORK/parallelepiped_x0.2.off" --contacts "$GB" --mu 0.2 --edges 8 --qr 0.05 --kappa 2 \
      --rule $rule --out "$WORK/fig3_x0.2_$rule.json" -q
  # Fig. 4: mu = 0.3, Q_r = 0.03, SFL with mu_l = 0.5 vs hard, same start grasp.
  "$CG" icr --arith exact --mesh "$BOX" --contacts "$GB" --model sfl --mu 0.3 --mu-torsion 0.5 --edges 8 --qr 0.03 \
      --rule $rule --out "$WORK/fig4_sfl_$rule.json" -q
  "$CG" icr --arith exact --mesh "$BOX" --contacts "$GB" --model hard --mu 0.3 --edges 8 --qr 0.03 \
      --rule $rule --out "$WORK/fig4_hard_$rule.json" -q
  # Fig. 4 on the same mesh scaled by 0.5 and 0.2 (same start faces): size dependence.
  for sc in 0.5 0.2; do
    "$CG" icr --arith exact --mesh "$WORK/parallelepiped_x$sc.off" --contacts "$GB" --model sfl --mu 0.3 --mu-torsion 0.5 \
        --edges 8 --qr 0.03 --rule $rule --out "$WORK/fig4_sfl_x${sc}_$rule.json" -q
    "$CG" icr --arith exact --mesh "$WORK/parallelepiped_x$sc.off" --contacts "$GB" --model hard --mu 0.3 \
        --edges 8 --qr 0.03 --rule $rule --out "$WORK/fig4_hard_x${sc}_$rule.json" -q
  done
  # Fig. 8: mu = 0.3, m = 8, Q_r = 0.05, theta = 3 deg; then theta = 3 deg and dp = 0.5.
  "$CG" icr --arith exact --mesh "$PART" --contacts "$GP" --mu 0.3 --edges 8 --qr 0.05 --normal-uncertainty 3 \
      --rule $rule --out "$WORK/fig8_normal_$rule.json" -q
  "$CG" icr --arith exact --mesh "$PART" --contacts "$GP" --mu 0.3 --edges 8 --qr 0.05 --normal-uncertainty 3 \
      --position-uncertainty 0.5 --rule $rule --out "$WORK/fig8_both_$rule.json" -q
done

# Five starting grasps per object (seeds 1-5), both conventions, and the dp sweep of Fig. 8
# (certified regions, primitive rule): $OUT/starts.csv and $OUT/fig8_dp_sweep.png/.pdf.
CERTGRASP_PYTHON_DIR="$BUILD/python" $PY papers/reproduction_starts.py "$WORK" "$OUT" 2> "$WORK/starts.log"

# Fig. 2 and 5 in 2D (plain geometry, optional in the issue).
$PY papers/fig2_fig5_2d.py "$OUT" > "$WORK/fig2_fig5.txt"
echo $(( $(date +%s) - START )) > "$WORK/run_seconds"
$PY papers/reproduction_report.py "$WORK" "$OUT" papers/reproduction.md "$CG"
