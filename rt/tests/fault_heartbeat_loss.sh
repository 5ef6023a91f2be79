#!/usr/bin/env bash
# The plant killed (SIGKILL) mid-trajectory, real time, with the missing-TPDO limit out of the way
# (--missing-limit 1000, 1 s): the master's heartbeat consumer is what sees it. FAULT
# `node N heartbeat lost after T ms` (T = the bus file's heartbeat_timeout_ms), and quick stop
# (0x000f -> 0x0002) to every drive, no torque with it, on the wire between T - the drives'
# heartbeat period (their last heartbeat may precede their last TPDOs by up to one) and T + 25 ms
# (the slack of fault_exec_kill) after the drives' last TPDO1.
# (In lockstep the master's heartbeat clock is cycle · period, and a plant that is gone makes
# every cycle wait out the 200 ms lockstep guard: 300 ms of heartbeat would take a minute.)
# Usage: fault_heartbeat_loss.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT
FAULT_RETRY_ON_STALL=1 . "$(dirname "$0")/fault_lib.sh" "$@"
hb_timeout=$(sed -n 's/^ *heartbeat_timeout_ms: *\([0-9]*\).*/\1/p' "$bus_file")
# the drives' heartbeat period (0x1017): heartbeat_ms in the drives: section
drive_hb=$(awk '/^drives:/ { d = 1 } d && /^ *heartbeat_ms:/ { print $2; exit }' "$bus_file")
[[ -n "$hb_timeout" && -n "$drive_hb" ]] || fail "no heartbeat_timeout_ms or drives.heartbeat_ms in $bus_file"
start_listener 60
start_plant plant --sync-timeout 1000
start_rt "$bus" --start --priority 80 --missing-limit 1000
wait_status "ACTIVE running" 20 >/dev/null || fail "the program did not start"
sleep 1
kill -KILL "$plant_pid"; wait "$plant_pid" 2>/dev/null
st=$(wait_status "FAULT" 5) || fail "no FAULT after the plant died: $st"
echo "after the kill: $st"
[[ "$st" == *"heartbeat lost after $hb_timeout ms"* ]] || fail "FAULT for another reason: $st"
sleep 0.2
out=$(cmd shutdown) || fail "shutdown refused: $out"
wait_exit "$rt_pid" 10 || fail "the executive did not exit after shutdown"
stop_listener; listen=$(cat "$work/listen.out")
echo "$listen"
run_check_log >/dev/null || fail "the LCM log is not readable to its end"
[[ "$(logval states)" == "INACTIVE>ACTIVE>FAULT"* ]] || fail "lifecycle: $(logval states)"
# when, on the wire: the first quick stop after the drives' last TPDO1 (the loop itself runs
# late cycles then: each waits out its deadline for TPDOs that do not come, so cycles are no clock)
for n in 1 2 3 4 5 6; do
  ms=$(sed -n "s/^node $n .*quick_stop_after_last_tpdo_ms \([0-9.]*\).*/\1/p" <<<"$listen")
  [[ -n "$ms" ]] || fail "drive $n: no quick stop after its last TPDO"
  is "$ms" ">=" $((hb_timeout - drive_hb)) && is "$ms" "<=" $((hb_timeout + 25)) ||
    fail "drive $n: quick stop $ms ms after the last TPDO, expected $((hb_timeout - drive_hb))..$((hb_timeout + 25))"
done
[[ "$(logval nonfinite)" == 0 ]] || fail "non-finite values in the telemetry"
for n in 1 2 3 4 5 6; do
  line=$(grep "^node $n " <<<"$listen")
  [[ "$line" == *"0x000f 0x0002"* ]] || fail "drive $n: no quick stop after operation: $line"
done
grep -q "nonzero_target_in_quick_stop 0" <<<"$listen" || fail "torque commanded together with quick stop"
echo "PASS: heartbeat loss: FAULT and quick stop $ms ms after the last TPDOs (consumer time $hb_timeout ms, drives' heartbeat $drive_hb ms), quick stop to all drives"
