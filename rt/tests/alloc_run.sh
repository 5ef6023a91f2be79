#!/usr/bin/env bash
# The thesis trajectory in lockstep with irb140-rt-alloccheck. Passes (exit 0, then "PASS")
# only when the program completed, the loop ran at least the program's duration in cycles
# (duration x rate, both from the executive's start line) and the loop thread made no
# allocator call after its start; otherwise exits 1 saying which. A run that stopped early
# (no plant, a fault) has nothing to count and is a failure, never "0 allocator calls".
# The plant starts away from the program's start, so the count covers the MoveJ to the start
# that the executive builds on the loop thread when the command arrives.
# Usage: alloc_run.sh BUILD SOURCE BUS_PORT LCM_PORT
set -u
build=$1 source=$2
# the built-in CANopen network: its three buses as the groups 239.255.40.1-3 on one port
bus="udp://239.255.40.1:$3,udp://239.255.40.2:$3,udp://239.255.40.3:$3"
lcm="udpm://239.255.76.67:$4?ttl=0"
"$build/plant_ode/irb140-plant" --bus "$bus" --lockstep -m "$source/models/irb140.yaml" \
  -d "$source/models/irb140-drives.yaml" --q0 10,-5,8,20,-15,30 >/dev/null 2>&1 &
plant=$!
out=$(mktemp)
trap 'kill -TERM $plant 2>/dev/null; wait $plant 2>/dev/null; rm -f "$out"' EXIT
sleep 0.3
timeout 90 "$build/rt/irb140-rt-alloccheck" --bus "$bus" --lcm "$lcm" --lockstep --start --exit-when-done \
  --priority 0 -q >"$out" 2>&1
status=$?
grep -E "program|max TCP|moves to the start|Loop statistics|final state|allocator" "$out"
fail() { echo "FAIL: $*"; exit 1; }
[ $status = 0 ] || fail "irb140-rt-alloccheck exited with status $status$([ $status = 124 ] && echo " (killed after 90 s)")"
grep -q "^Per move (program completed)" "$out" || fail "the program did not complete"
grep -q "^moves to the start: 1 " "$out" || fail "no move to the start was built and run"
# start line: '..., CTC at 1000 Hz lockstep, program "..." (9 segments, 18.0 s)'
rate=$(sed -n 's/.* at \([0-9.]*\) Hz.*program ".*/\1/p' "$out" | head -n 1)
duration=$(sed -n 's/.*program ".*" ([0-9]* segments, \([0-9.]*\) s).*/\1/p' "$out" | head -n 1)
cycles=$(sed -n 's/^Loop statistics over .* s (\([0-9]*\) cycles at .*/\1/p' "$out")
[ -n "$rate" ] && [ -n "$duration" ] || fail "no rate or program duration in the start line"
[ -n "$cycles" ] || fail "no loop statistics (cycle count)"
need=$(awk -v r="$rate" -v d="$duration" 'BEGIN { printf "%d", r * d }')
[ "$cycles" -ge "$need" ] || fail "the loop ran $cycles cycles, fewer than the program's $need ($duration s at $rate Hz)"
calls=$(sed -n 's/^loop thread allocator calls after start: \([0-9]*\)$/\1/p' "$out")
[ -n "$calls" ] || fail "no allocator count"
[ "$calls" = 0 ] || fail "$calls allocator calls on the loop thread after its start"
echo "PASS: program completed in $cycles cycles (>= $need), no allocator call on the loop thread after its start"
