#!/usr/bin/env bash
# Commands over LCM against a live plant + executive: activate, start, a bumpless switch of
# controller mid-run, a stop of the program, joint moves retargeted mid-way, quick stop, reset, and the rejections (illegal in the state, bad values,
# malformed bytes), each asserted from the replies and the executive's status.
# Usage: commands.sh BUILD SOURCE BUS_PORT LCM_PORT
set -u
build=$1 source=$2
# the built-in CANopen network: its three buses as the groups 239.255.40.1-3 on one port
bus="udp://239.255.40.1:$3,udp://239.255.40.2:$3,udp://239.255.40.3:$3"
lcm="udpm://239.255.76.67:$4?ttl=0"
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; wait "$p" 2>/dev/null; done; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- executive:"; cat "$work/rt.log"; exit 1; }
cmd() { "$build/rt/irb140-cmd" --lcm "$lcm" --timeout 3 "$@"; }
expect_ok() { out=$(cmd "$@") || fail "'$*' was not accepted: $out"; echo "$* -> $out"; }
expect_rejected() {  # expect_rejected "reason substring" args...
  local want=$1; shift
  out=$(cmd "$@"); rc=$?
  [[ $rc -eq 1 ]] || fail "'$*' should be rejected (exit $rc): $out"
  [[ "$out" == *"$want"* ]] || fail "'$*' rejected for another reason: $out (wanted: $want)"
  echo "$* -> $out"
}

# both daemons real-time processes when allowed; a busy machine's pauses must not fault the run
chrt=()
chrt -f 70 true 2>/dev/null && chrt=(chrt -f 70)
"${chrt[@]}" "$build/plant_ode/irb140-plant" --bus "$bus" -m "$source/models/irb140.yaml" -d "$source/models/irb140-drives.yaml" \
  --rate 500 --sync-timeout 500 >"$work/plant.log" 2>&1 &
pids+=($!)
sleep 0.3
"$build/rt/irb140-rt" --bus "$bus" --lcm "$lcm" --priority 80 --missing-limit 50 -q --rate 500 \
  --log "$work/run.lcm" >"$work/rt.log" 2>&1 &
rt_pid=$!
pids+=($rt_pid)
sleep 1

expect_rejected "activate first" start
expect_rejected "not in [0.001, 2000]" omega nan
expect_rejected "not in [0.001, 2000]" omega -5
expect_rejected "malformed command" --raw 0102030405
expect_ok --wait-drives --wait-state ACTIVE activate
expect_rejected "already active" activate
expect_ok start
sleep 2
expect_ok switch pid
sleep 1
expect_ok switch ctc
expect_ok omega 80
status=$(cmd status) || fail "no status"
[[ "$status" == *"ACTIVE running"* ]] || fail "not running after the switches: $status"
# a commanded stop: the program decelerates (jerk-limited online move) to rest and holds there
expect_ok stop
for _ in $(seq 30); do status=$(cmd status); [[ "$status" == *"running"* ]] || break; sleep 0.1; done
[[ "$status" == "state ACTIVE" ]] || fail "still running after stop: $status"
# joint moves: out of range and malformed targets refused, then a move retargeted mid-way
expect_rejected "outside joint 1's range" move-joints 500,0,0,0,0,0
expect_rejected "outside joint 3's range" move-joints 0,0,nan,0,0,0
expect_ok move-joints 10,5,8,20,15,30
sleep 0.2
expect_rejected "a joint move is running" start
expect_ok move-joints 5,3,4,10,8,15
expect_ok move-to-start
sleep 3
status=$(cmd status)
[[ "$status" == "state ACTIVE" ]] || fail "after the moves: $status"
expect_ok --wait-state QUICK_STOP quick-stop
expect_rejected "reset first" start
expect_ok --wait-state INACTIVE reset
status=$(cmd status)
[[ "$status" == "state INACTIVE" ]] || fail "after reset: $status"
expect_ok shutdown
for _ in $(seq 50); do kill -0 "$rt_pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$rt_pid" 2>/dev/null && fail "the executive did not exit after shutdown"
wait "$rt_pid"; rc=$?
[[ $rc -eq 0 ]] || fail "executive exit status $rc"
grep -q "final state INACTIVE" "$work/rt.log" || fail "final state is not INACTIVE"
grep -q "FAULT" "$work/rt.log" && fail "a FAULT happened"
# outside the program (hold, the stop, the joint moves and their retargets, the move to the
# start) the reference is jerk-limited: its acceleration changes by at most
# j_max·dt = 10·0.25·qdd_max·dt per cycle (largest qdd_max of models/irb140.yaml, 4000 °/s²,
# 500 Hz), its velocity by at most a_max·dt (the stop starts below these limits: no widening)
steps=$("$build/rt/tests/check_log" "$work/run.lcm" | grep '^offprogram_ref_step') || fail "check_log failed"
echo "$steps"
read -r _ _ pairs _ dq _ dqd _ dqdd <<<"$steps"
awk -v n="$pairs" -v dqd="$dqd" -v dqdd="$dqdd" 'BEGIN {
  amax = 0.25 * 4000 * 3.14159265358979 / 180; dt = 1 / 500.0
  exit !(n > 1000 && dqd <= amax * dt * 1.000001 && dqdd <= 10 * amax * dt * 1.000001) }' ||
  fail "reference not jerk-limited outside the program: $steps"
# the switch to the PID was bumpless (the torque step no bigger than the ordinary ones)
"$build/rt/switch_check" "$work/run.lcm" || fail "controller switch not bumpless (see above)"
echo "PASS"
