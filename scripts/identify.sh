#!/bin/sh
# The identification recipe (docs/identification.md): excitation on the realistic plant with
# the executive, LCM log, identification, validation on a second trajectory, and closing the
# loop (thesis trajectory, CTC omega = 100, nominal vs identified model).
# Usage: scripts/identify.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, build/identify)
set -eu
BUILD=${1:-build}
OUT=${2:-$BUILD/identify}
mkdir -p "$OUT"
PLANT=$BUILD/plant_ode/irb140-plant
RT=$BUILD/rt/irb140-rt
ID=$BUILD/tools/ident/irb140-ident
D="-d models/irb140-drives.yaml -p realistic"

run() { # run NAME PORT PROGRAM CONTROLLER [rt options...]
    name=$1; port=$2; prog=$3; ctrl=$4; shift 4
    B="udp://239.255.40.1:$port"; U="udpm://239.255.76.67:$((port + 100))?ttl=0"
    $PLANT --bus "$B" --lockstep -m models/irb140.yaml $D --truth "$OUT/$name.truth" &
    pid=$!
    $RT --bus "$B" --lockstep --start --exit-when-done --priority 0 --lcm "$U" --log "$OUT/$name.lcm" \
        $D -q --program "$prog" --controller "$ctrl" "$@" > "$OUT/$name.rt.txt" 2>&1 || status=$?
    kill "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    tail -n 20 "$OUT/$name.rt.txt"
    return ${status:-0}
}

echo "== excitation (PD + gravity, nominal model)"
run excitation 47301 trajectories/excitation.yaml pdg
echo "== identification"
$ID identify "$OUT/excitation.lcm" $D -o "$OUT/identified.yaml" --report "$OUT/ident.txt" --csv "$OUT/ident.csv" \
    --truth-model models/irb140.yaml --truth-drives models/irb140-drives.yaml --truth-profile realistic
echo "== validation"
run validation 47302 trajectories/validation.yaml pdg
$ID validate "$OUT/validation.lcm" --model "$OUT/identified.yaml" $D \
    --noise-drives models/irb140-drives.yaml --noise-profile realistic
echo "== closing the loop: thesis trajectory, CTC omega = 100"
run ctc-nominal 47303 trajectories/thesis.yaml ctc --omega 100
run ctc-identified 47304 trajectories/thesis.yaml ctc --omega 100 --model "$OUT/identified.yaml"
