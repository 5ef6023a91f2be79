#!/bin/sh
# Payload identification on the realistic drive profile, offline (docs/identification.md,
# "Payload"): for 0.5, 3 and 6 kg payloads the controller is not told about,
#   1. synth: 5 s of trajectories/payload-excitation.yaml under CTC w = 100 with the arm's model
#      (no payload) on a plant carrying the payload (irb140-ident synth --plant-payload);
#   2. irb140-ident payload: the payload from that log with the arm's model fixed, scored against
#      the true payload (every error within 3 standard errors, or exit 1);
#   3. irb140-sim: the thesis trajectory, CTC w = 100, max/RMS TCP error with the payload
#      (a) absent, (b) on the plant but not told, (c) identified, (d) true (told exactly).
# Gate (exit 1 otherwise): (c)'s max TCP error <= 1.25 x (d)'s for every payload whose run (d)
# stays within the torque limits (6 kg does not: joint 2 reaches its 150 N*m on the thesis
# trajectory even when the controller knows the payload exactly; its rows say "limits hit"). The arm's model is the known one (the plant's rigid bodies + the drive file's terms,
# `prior --friction`) and, without --quick, also the one identified from 30 s of
# trajectories/excitation.yaml (as in ident.identify-realistic).
# Usage: scripts/payload.sh [--quick] [BUILD_DIR] [OUT_DIR]   (defaults build, BUILD_DIR/payload)
set -eu
QUICK=0
if [ "${1:-}" = "--quick" ]; then QUICK=1; shift; fi
ROOT=$(cd "$(dirname "$0")/.." && pwd)
B=${1:-build}
O=${2:-$B/payload}
mkdir -p "$O"
ID=$B/tools/ident/irb140-ident
SIM=$B/tools/irb140-sim
DR="$ROOT/models/irb140-drives.yaml"
PL="$ROOT/tests/data/payload"
EX="$ROOT/trajectories/payload-excitation.yaml"
TH="$ROOT/trajectories/thesis.yaml"

"$ID" prior -d "$DR" -p realistic --friction -o "$O/known.yaml" >/dev/null
ARMS="known"
if [ $QUICK = 0 ]; then
    "$ID" prior -d "$DR" -p realistic -o "$O/prior.yaml" >/dev/null
    "$ID" synth -P "$ROOT/trajectories/excitation.yaml" -o "$O/arm.lcm" -d "$DR" -p realistic -m "$O/prior.yaml" \
        -c ctc --omega 100 >/dev/null
    "$ID" identify "$O/arm.lcm" -d "$DR" -p realistic -m "$O/prior.yaml" -o "$O/identified.yaml" >/dev/null
    ARMS="known identified"
fi

# max and RMS TCP error [um] of one irb140-sim run and whether the torques stayed within their
# limits: "max rms yes|NO"
track() {
    "$SIM" -p "$TH" -c ctc -w 100 -d "$DR" --profile realistic "$@" |
        awk '/^overall/ {m = $2; r = $3} /^torques within limits/ {l = $4} END {print m, r, l}'
}
# the table's cell of a run: "max | rms" with a note when a limit was hit
cells() { if [ "$3" = yes ]; then echo "$1 | $2"; else echo "$1 (limits hit) | $2"; fi; }

status=0
echo "| arm model | payload | controller told | mass [kg] (std) | COM [mm] (std) | max TCP [um] | RMS TCP [um] |"
echo "|---|---|---|---|---|---|---|"
for arm in $ARMS; do
    M="$O/$arm.yaml"
    set -- $(track -m "$M")
    echo "| $arm | none | - | | | $(cells "$@") |"
    for kg in 0.5 3 6; do
        T="$PL/payload-${kg}kg.yaml"
        L="$O/excite-${kg}kg.lcm"
        "$ID" synth -P "$EX" -o "$L" -d "$DR" -p realistic -m "$O/known.yaml" -c ctc --omega 100 --plant-payload "$T" >/dev/null
        if ! "$ID" payload "$L" -m "$M" -d "$DR" -p realistic -o "$O/$arm-${kg}kg.yaml" --truth-payload "$T" \
            --max-sigma 3 >"$O/$arm-${kg}kg.txt"; then
            echo "payload ${kg} kg ($arm arm): estimate beyond 3 sigma ($O/$arm-${kg}kg.txt)" >&2
            status=1
            continue
        fi
        mass=$(awk '/^mass/ {print $2, "(" $5 ")"}' "$O/$arm-${kg}kg.txt")
        com=$(awk '/^COM in/ {printf "%s %s %s (%s %s %s)", $7, $8, $9, $11, $12, $13}' "$O/$arm-${kg}kg.txt" | tr -d ')' )
        com="$com)"
        nt=$(cells $(track -m "$M" --plant-payload "$T"))
        set -- $(track -m "$M" --plant-payload "$T" --payload "$O/$arm-${kg}kg.yaml"); id_max=$1; id=$(cells "$@")
        set -- $(track -m "$M" --plant-payload "$T" --payload "$T"); tr_max=$1; tr_ok=$3; tr=$(cells "$@")
        echo "| $arm | $kg kg | no | | | $nt |"
        echo "| $arm | $kg kg | identified | $mass | $com | $id |"
        echo "| $arm | $kg kg | true | $kg | | $tr |"
        if [ "$tr_ok" = yes ] && ! awk -v i="$id_max" -v t="$tr_max" 'BEGIN { exit !(i <= 1.25 * t) }'; then
            echo "payload ${kg} kg ($arm arm): identified $id_max um vs true $tr_max um (limit 1.25x)" >&2
            status=1
        fi
    done
done
exit $status
