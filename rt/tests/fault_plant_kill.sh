#!/usr/bin/env bash
# The plant killed (SIGKILL) mid-trajectory (lockstep, CANopen): the master enters FAULT within 3
# cycles of the last complete TPDOs (--missing-limit), commands quick stop to every drive and
# publishes the reason; a restarted plant does not make it resume: activation is refused until
# RESET, and after it as long as the restarted drives are unconfigured (a CiA 301 node that
# boots loses its PDO mapping; the master configures only before its loop); the restarted
# drives stay braked (no motion in the ground truth) meanwhile; a new executive boots them and
# activates.
# Usage: fault_plant_kill.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT
. "$(dirname "$0")/fault_lib.sh" "$@"
# a heavier inner step slows lockstep down to about real time, so that "mid-trajectory" is easy to hit
plant_args=(--lockstep --inner-step 2e-5)
start_listener 120
start_plant plant1 "${plant_args[@]}"
start_rt "$bus" --lockstep --start --priority 0
wait_status "ACTIVE running" 60 >/dev/null || fail "the program did not start"
sleep 1
st=$(cmd status) || fail "no status"
[[ "$st" == *"ACTIVE running"* ]] || fail "not running before the kill: $st"
kill -KILL "$plant_pid"; wait "$plant_pid" 2>/dev/null
echo "plant killed while: $st"
st=$(wait_status "FAULT" 10) || fail "no FAULT after the plant died: $st"
echo "after the kill: $st"
[[ "$st" == *"no feedback for 3 consecutive cycles"* ]] || fail "wrong reason: $st"

# restart the plant: the executive must stay in FAULT, its drives braked
start_plant plant2 "${plant_args[@]}" --truth "$work/truth2.txt"
sleep 1.5
st=$(cmd status); echo "plant restarted: $st"
[[ "$st" == "state FAULT"* ]] || fail "left FAULT on its own after the plant came back: $st"
out=$(cmd activate); rc=$?
[[ $rc -eq 1 ]] || fail "activate in FAULT was not refused ($rc): $out"
echo "activate in FAULT -> $out"
out=$(cmd start); [[ $? -eq 1 ]] || fail "start in FAULT was not refused: $out"
echo "start in FAULT -> $out"
# the restarted plant's joints have not moved and every brake is engaged
# (the file is still being written: only complete rows count)
awk '!/^#/ && NF == 38 { n++; if ($NF != 63) bad++; for (i = 2; i <= 7; i++) { if (n == 1) q[i] = $i; d = $i - q[i]; if (d < 0) d = -d; if (d > m) m = d } }
     END { printf "restarted plant before reset: %d rows, brakes released in %d, max |dq| %.3g rad\n", n, bad, m; exit !(n > 0 && bad == 0 && m < 1e-6) }' \
  "$work/truth2.txt" || fail "the restarted plant moved or released a brake before RESET"
out=$(cmd --wait-state INACTIVE reset) || fail "reset refused: $out"
echo "reset -> $out"
# the restarted drives booted afresh: PRE-OPERATIONAL, their configuration (PDO mappings,
# heartbeats, mode) lost; the master configures by SDO only before its loop, so they send no
# TPDO and activation stays refused: the state of every joint is unknown
out=$(cmd activate); rc=$?
[[ $rc -eq 1 && "$out" == *"not every drive has sent feedback"* ]] || fail "activate with unconfigured drives not refused ($rc): $out"
echo "activate after reset, drives unconfigured -> $out"
out=$(cmd shutdown) || fail "shutdown refused: $out"
wait_exit "$rt_pid" 10 || fail "the executive did not exit after shutdown"
[[ $exit_rc -eq 0 ]] || fail "executive exit status $exit_rc"
run_check_log || fail "the LCM log is not readable to its end"
[[ "$(logval states)" == "INACTIVE>ACTIVE>FAULT>INACTIVE" ]] || fail "lifecycle: $(logval states)"
fa=$(logval fault_after)
is "$fa" "<=" 3 || fail "FAULT $fa cycles after the last complete feedback (> 3)"
[[ "$(logval nonfinite)" == 0 ]] || fail "non-finite values in the telemetry"
[[ "$(logval tau_outside_active)" == 0 ]] || fail "torque commanded outside ACTIVE"
# a new executive boots and configures the restarted drives: activation works again
start_rt "$bus" --lockstep --priority 0
out=$(cmd --wait-drives --wait-state ACTIVE activate) || fail "activate with a new executive refused: $out"
echo "a new executive, activate -> $out"
sleep 0.5
out=$(cmd shutdown) || fail "shutdown refused: $out"
wait_exit "$rt_pid" 10 || fail "the new executive did not exit after shutdown"
[[ $exit_rc -eq 0 ]] || fail "new executive exit status $exit_rc"
stop_listener; listen=$(cat "$work/listen.out")
echo "$listen"
# every drive got enable operation, then quick stop at the fault
for n in 1 2 3 4 5 6; do
  line=$(grep "^node $n " <<<"$listen")
  [[ "$line" == *"0x000f 0x0002"* ]] || fail "drive $n: no quick stop after operation: $line"
done
grep -q "nonzero_target_in_quick_stop 0" <<<"$listen" || fail "torque commanded together with quick stop"
echo "PASS: FAULT $fa cycles after the plant's last feedback, quick stop to all drives, no resume before reset + activate; restarted drives unconfigured until a new executive boots them"
