#!/bin/sh
# Precision on the realistic drives (docs/results.md, "Drive loops in CSP"): the ODE plant's six
# CiA 402 drives and the executive as their CANopen master, lockstep, the thesis trajectory;
# each row one plant + executive run, printed with the command that gives it:
#   CST + CTC w = 100 (the executive closes the loop through the current lag and friction),
#   CSP + the model's feed-forward (the drives' own 8 kHz position/velocity loops; 60B2h from
#   the nominal, identified or true model), and a 3 kg payload on the plant: not told, then
#   identified on the same daemons (a 5 s excitation in CST + CTC, irb140-ident payload) and
#   told. Columns: max and RMS TCP error (the executive's), peak |current| per motor (the
#   plant's ground truth), the drives' loop rate (the drive file's loop_rate, default 8 kHz).
# Needs the identified model of scripts/identify.sh (make identify) in BUILD/identify.
# Usage: scripts/csp-results.sh [BUILD_DIR] [OUT_DIR]   (defaults build, BUILD_DIR/csp-results)
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
B=$(cd "${1:-build}" && pwd)
O=${2:-$B/csp-results}
mkdir -p "$O"
PLANT=$B/plant_ode/irb140-plant RT=$B/rt/irb140-rt ID=$B/tools/ident/irb140-ident
DR=$ROOT/models/irb140-drives.yaml
PL=$ROOT/tests/data/payload/payload-3kg.yaml
IDENTIFIED=$B/identify/identified.yaml
[ -f "$IDENTIFIED" ] || { echo "csp-results: $IDENTIFIED missing: run scripts/identify.sh $B (make identify) first" >&2; exit 2; }
PORT=47690 LCM=8190 # tools' range of scripts (tests/CMakeLists.txt): bus 47690, LCM 8190
NET="udp://239.255.40.1:$PORT,udp://239.255.40.2:$PORT,udp://239.255.40.3:$PORT"
PLANT_PID=
cleanup() { [ -n "$PLANT_PID" ] && kill "$PLANT_PID" 2>/dev/null; true; }
trap cleanup EXIT INT TERM

# run NAME PLANT_OPTS -- RT_OPTS: one lockstep run of trajectories/thesis.yaml (the thesis
# program with its waits, as scripts/identify.sh runs it), or of RT_OPTS' --program
run() {
    name=$1; shift
    popts=""
    while [ "$1" != "--" ]; do popts="$popts $1"; shift; done
    shift
    # shellcheck disable=SC2086
    "$PLANT" --bus "$NET" --lockstep -m "$ROOT/models/irb140.yaml" -d "$DR" -p realistic $popts \
        --truth "$O/$name.truth" >"$O/$name.plant.txt" 2>&1 &
    PLANT_PID=$!
    sleep 0.3
    status=0
    "$RT" --bus "$NET" --lockstep --start --exit-when-done --priority 0 -q --lcm "udpm://239.255.76.67:$LCM?ttl=0" \
        --log "$O/$name.lcm" --drives "$DR" -p realistic --program "$ROOT/trajectories/thesis.yaml" "$@" \
        >"$O/$name.rt.txt" 2>&1 || status=$?
    kill "$PLANT_PID" 2>/dev/null || true
    wait "$PLANT_PID" 2>/dev/null || true
    PLANT_PID=
    if [ $status != 0 ] || ! grep -q "program completed" "$O/$name.rt.txt"; then
        echo "csp-results: the $name run failed (status $status):" >&2
        tail -n 20 "$O/$name.rt.txt" >&2
        exit 1
    fi
}
# row LABEL NAME: max, RMS [um] from the executive; peak |current| [A] per motor from the truth
row() {
    tcp=$(awk '$1 == "all" { printf "%s | %s", $2, $3; exit }' "$O/$2.rt.txt")
    amps=$(awk '!/^#/ { for (j = 0; j < 6; ++j) { c = $(26 + j); if (c < 0) c = -c; if (c > m[j]) m[j] = c } }
                END { printf "%.2f %.2f %.2f %.2f %.2f %.2f", m[0], m[1], m[2], m[3], m[4], m[5] }' "$O/$2.truth")
    echo "| $1 | $tcp | $amps | $3 |"
}

"$ID" prior -d "$DR" -p realistic --friction -o "$O/true-model.yaml" >/dev/null
run cst-ctc-identified -- --controller ctc --omega 100 -m "$IDENTIFIED"
run csp-nominal -- --mode CSP
run csp-identified -- --mode CSP -m "$IDENTIFIED"
run csp-true -- --mode CSP -m "$O/true-model.yaml"
run csp-identified-3kg-not-told --payload "$PL" -- --mode CSP -m "$IDENTIFIED"
# the payload identified on the daemons: excitation in CST + CTC with the arm's model, the
# plant carrying the payload; then the payload from that log, the arm's model fixed
run payload-excitation --payload "$PL" -- --controller ctc --omega 100 -m "$IDENTIFIED" \
    --program "$ROOT/trajectories/payload-excitation.yaml"
"$ID" payload "$O/payload-excitation.lcm" -m "$IDENTIFIED" -d "$DR" -p realistic -o "$O/payload-identified.yaml" \
    --truth-payload "$PL" >"$O/payload-ident.txt" 2>&1 || { cat "$O/payload-ident.txt" >&2; exit 1; }
run csp-identified-3kg-identified --payload "$PL" -- --mode CSP -m "$IDENTIFIED" --payload "$O/payload-identified.yaml"

echo "| realistic plant, thesis trajectory, lockstep | max TCP [µm] | RMS TCP [µm] | peak current j1..j6 [A] | drive loops |"
echo "|---|---|---|---|---|"
row "CST + CTC ω = 100, identified model" cst-ctc-identified "— (torque at 1 kHz)"
row "CSP + feed-forward, nominal model" csp-nominal "8 kHz"
row "CSP + feed-forward, identified model" csp-identified "8 kHz"
row "CSP + feed-forward, true model" csp-true "8 kHz"
row "CSP + feed-forward (identified), 3 kg not told" csp-identified-3kg-not-told "8 kHz"
row "CSP + feed-forward (identified), 3 kg identified" csp-identified-3kg-identified "8 kHz"
echo
echo "payload identified on the daemons: $(grep -m1 -i "mass" "$O/payload-ident.txt" || true)"
