#!/bin/sh
# The runs of papers/icr_objective.md: the best-Q start against starts chosen for their certified
# regions (icr --contacts auto --start-objective ...), one RESULT.json per run in $WORK.
#   papers/run_icr_objective.sh          (from the repository root; about 15 min on one core)
# Needs the CLI built in build (or BUILD=dir), its test data (build/test-data) and Debian's
# /usr/bin/python3 with numpy (papers/make_objects.py).
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
WORK=${WORK:-$BUILD/icr_objective}
CG="$BUILD/certgrasp"
DATA="$BUILD/test-data"
mkdir -p "$WORK"
/usr/bin/python3 papers/make_objects.py "$WORK" > "$WORK/objects.txt"
run() {  # NAME OBJECTIVE ICR-OPTIONS...
  name=$1; obj=$2; shift 2
  extra=""
  [ "$obj" = quality ] || extra="--start-objective $obj --candidates 4"
  start=$(date +%s.%N)
  "$CG" icr "$@" --contacts auto --fingers 4 --restarts 8 $extra --quiet --out "$WORK/${name}_$obj.json"
  echo "$name $obj $(echo "$(date +%s.%N) - $start" | bc) s" >> "$WORK/times.txt"
}
: > "$WORK/times.txt"
for obj in quality icr-total; do
  run fig3 $obj --mesh "$WORK/parallelepiped.off" --mu 0.2 --edges 8 --qr 0.05 --kappa 2
  run fig4hard $obj --mesh "$WORK/parallelepiped.off" --mu 0.3 --edges 8 --qr 0.03
  run fig4sfl $obj --mesh "$WORK/parallelepiped.off" --model sfl --mu 0.3 --mu-torsion 0.5 --edges 8 --qr 0.03
  run fig8 $obj --mesh "$WORK/workpiece.off" --mu 0.3 --edges 8 --qr 0.05 --normal-uncertainty 3
  run fandisk $obj --mesh "$DATA/fandisk.off" --mu 0.5 --edges 4 --alpha 1/2
  run elephant $obj --mesh "$DATA/elephant.off" --mu 0.5 --edges 4 --alpha 1/2 --rho auto
done
run fig3 icr-min --mesh "$WORK/parallelepiped.off" --mu 0.2 --edges 8 --qr 0.05 --kappa 2
for f in "$WORK"/*_*.json; do
  /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); s=j['region_sizes']; \
print(sys.argv[1], j['contacts'], round(j['q_s'], 4), j['regions_kind'], s, sum(s) if min(s) else 0, min(s))" "$f"
done
cat "$WORK/times.txt"
