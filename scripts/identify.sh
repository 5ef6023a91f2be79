#!/bin/sh
# The identification recipe (docs/identification.md) against the real daemons: irb140-plant
# (realistic drives, lockstep, ground truth to a file for scoring only) and irb140-rt (lockstep,
# LCM log). Steps:
#   1. controller model for the excitation: the nominal (thesis) model plus the drives' datasheet
#      armature N^2*J_r (irb140-ident prior); nominal-model control cannot move the realistic wrist
#   2. excitation trajectory, CTC omega = 100 with that model -> excitation.lcm
#   3. irb140-ident identify -> identified.yaml, ident.txt, ident.csv (scored against the truth)
#   4. validation trajectory (a second, different one), same controller -> validate.txt: torque
#      prediction, identified vs nominal, and the raw error against the injected current noise
#   5. closing the loop: the thesis trajectory, CTC omega = 100, with four controller models:
#      (a) the nominal thesis model, (b) the datasheet prior of step 1, (c) the identified model,
#      (d) the plant's true model (rigid bodies + every drive term; known only in simulation)
#      -> closing-the-loop.md (max / RMS TCP error). Target: what identification adds beyond the
#      datasheet prior, max TCP error (c) <= (b) and (c) <= 1.05 x (d). (a) is shown for scale only:
#      the prior alone is already far better than the nominal model.
# Usage: scripts/identify.sh [--short] [--port-base P] [BUILD_DIR] [OUT_DIR]
#   defaults: build, BUILD_DIR/identify; --short: trajectories/excitation-short.yaml (20 s,
#   for the ctest)
#   --port-base P: bus ports P+1..P+6 (each the groups 239.255.40.1-3 of the CANopen network),
#   LCM ports 8100+(P-47600)+1..6;
#   P in 47600, 47610, ..., 47690 (default 47600), so that concurrent runs never share a bus.
# Exit status: 0 when every step ran, the validation met its noise-floor gate (1.2x) and the
# closing-the-loop target was met; 1 otherwise.
set -eu
SHORT=0
PORT_BASE=47600
while [ $# -gt 0 ]; do
    case $1 in
    --short) SHORT=1; shift ;;
    --port-base) PORT_BASE=$2; shift 2 ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    -*) echo "identify.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
    esac
done
case $PORT_BASE in
    476[0-9]0) ;;
    *) echo "identify.sh: --port-base must be one of 47600, 47610, ..., 47690" >&2; exit 2 ;;
esac
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-build}
OUT=${2:-$BUILD/identify}
mkdir -p "$OUT"
BUILD=$(cd "$BUILD" && pwd)
OUT=$(cd "$OUT" && pwd)
cd "$ROOT"
PLANT=$BUILD/plant_ode/irb140-plant
RT=$BUILD/rt/irb140-rt
ID=$BUILD/tools/ident/irb140-ident
for b in "$PLANT" "$RT" "$ID"; do
    [ -x "$b" ] || { echo "identify.sh: $b not built" >&2; exit 2; }
done
D="-d models/irb140-drives.yaml -p realistic"
TRUTH="--truth-model models/irb140.yaml --truth-drives models/irb140-drives.yaml --truth-profile realistic"
EXCITATION=trajectories/excitation.yaml
[ $SHORT = 1 ] && EXCITATION=trajectories/excitation-short.yaml

PLANT_PID=
cleanup() { [ -n "$PLANT_PID" ] && kill "$PLANT_PID" 2>/dev/null; true; }
trap cleanup EXIT INT TERM

run() { # run NAME N PROGRAM [rt options...]: plant + executive on bus port PORT_BASE + N
    name=$1; n=$2; prog=$3; shift 3
    P=$((PORT_BASE + n)) # the built-in CANopen network: its three buses the groups 239.255.40.1-3 on P
    B="udp://239.255.40.1:$P,udp://239.255.40.2:$P,udp://239.255.40.3:$P"
    U="udpm://239.255.76.67:$((8100 + PORT_BASE - 47600 + n))?ttl=0"
    rm -f "$OUT/$name.lcm" "$OUT/$name.truth"
    $PLANT --bus "$B" --lockstep -m models/irb140.yaml $D --truth "$OUT/$name.truth" > "$OUT/$name.plant.txt" 2>&1 &
    PLANT_PID=$!
    status=0
    $RT --bus "$B" --lockstep --start --exit-when-done --priority 0 --lcm "$U" --log "$OUT/$name.lcm" \
        $D -q --program "$prog" "$@" > "$OUT/$name.rt.txt" 2>&1 || status=$?
    kill "$PLANT_PID" 2>/dev/null || true
    wait "$PLANT_PID" 2>/dev/null || true
    PLANT_PID=
    if [ $status != 0 ] || ! grep -q "program completed" "$OUT/$name.rt.txt"; then
        echo "identify.sh: the $name run failed (status $status):" >&2
        tail -n 20 "$OUT/$name.rt.txt" >&2
        exit 1
    fi
    grep "max TCP position error" "$OUT/$name.rt.txt"
}
tcp() { # max and RMS TCP error [um] over the whole program, from the executive's summary
    awk '$1 == "all" { print $2, $3; exit }' "$OUT/$1.rt.txt"
}

echo "== controller model for the excitation: nominal + datasheet armature"
$ID prior $D -o "$OUT/controller-prior.yaml"
echo "== excitation ($EXCITATION; CTC omega = 100, nominal model + armature)"
run excitation 1 $EXCITATION --controller ctc --omega 100 --model "$OUT/controller-prior.yaml"
echo "== identification"
$ID identify "$OUT/excitation.lcm" $D -m "$OUT/controller-prior.yaml" -o "$OUT/identified.yaml" \
    --report "$OUT/ident.txt" --csv "$OUT/ident.csv" $TRUTH > "$OUT/identify.out.txt" 2>&1 || {
    tail -n 20 "$OUT/identify.out.txt" >&2
    echo "identify.sh: identification failed" >&2
    exit 1
}
grep -E "^irb140-ident:|^base parameters:|^WLS|^Ceres|^largest|^time per stage" "$OUT/identify.out.txt"
echo "== validation (trajectories/validation.yaml, same controller)"
run validation 2 trajectories/validation.yaml --controller ctc --omega 100 --model "$OUT/controller-prior.yaml"
# (no pipe into tee: /bin/sh has no pipefail, the pipeline's status would be tee's)
status=0
$ID validate "$OUT/validation.lcm" --model "$OUT/identified.yaml" $D \
    --noise-drives models/irb140-drives.yaml --noise-profile realistic --max-noise-ratio 1.2 \
    > "$OUT/validate.txt" 2>&1 || status=$?
cat "$OUT/validate.txt"
if [ $status != 0 ]; then
    echo "identify.sh: validation failed (status $status): the identified model's torque prediction is not within 1.2x the noise floor" >&2
    exit 1
fi
echo "== closing the loop: thesis trajectory, CTC omega = 100"
$ID prior $D --friction -o "$OUT/plant-true-model.yaml" > /dev/null
run ctc-nominal 3 trajectories/thesis.yaml --controller ctc --omega 100
run ctc-prior 5 trajectories/thesis.yaml --controller ctc --omega 100 --model "$OUT/controller-prior.yaml"
run ctc-identified 4 trajectories/thesis.yaml --controller ctc --omega 100 --model "$OUT/identified.yaml"
run ctc-true 6 trajectories/thesis.yaml --controller ctc --omega 100 --model "$OUT/plant-true-model.yaml"
set -- $(tcp ctc-nominal) $(tcp ctc-prior) $(tcp ctc-identified) $(tcp ctc-true)
[ $# = 8 ] || { echo "identify.sh: no TCP error summary in a closing-the-loop run" >&2; exit 1; }
{
    echo "| controller model (CTC omega = 100, realistic plant) | max TCP error [um] | RMS TCP error [um] |"
    echo "|---|---|---|"
    echo "| (a) nominal thesis model | $1 | $2 |"
    echo "| (b) nominal + datasheet armature (the prior; the excitation's controller) | $3 | $4 |"
    echo "| (c) identified model | $5 | $6 |"
    echo "| (d) the plant's true model (simulation only) | $7 | $8 |"
    awk -v a="$1" -v b="$3" -v c="$5" -v d="$7" 'BEGIN {
        printf "\nmax error: (a)/(c) = %.1f (for scale), (b)/(c) = %.3f (target >= 1), (c)/(d) = %.3f (target <= 1.05)\n",
               a / c, b / c, c / d }'
} > "$OUT/closing-the-loop.md"
cat "$OUT/closing-the-loop.md"
awk -v b="$3" -v c="$5" 'BEGIN { exit !(c <= b) }' || {
    echo "identify.sh: closing the loop: the identified model ($5 um) is worse than the datasheet prior ($3 um)" >&2
    exit 1
}
awk -v c="$5" -v d="$7" 'BEGIN { exit !(c <= 1.05 * d) }' || {
    echo "identify.sh: closing the loop: the identified model ($5 um) is more than 1.05x the true model ($7 um)" >&2
    exit 1
}
echo "identify.sh: done; outputs in $OUT"
