#!/usr/bin/env bash
# Bus faults during a real-time run of the thesis trajectory (5 s of it, 1 kHz): frames lost,
# delayed past the cycle's deadline or duplicated on the executive's receive side (the
# user-space bus's injection, udp://G:P?drop=..&delay=..&dup=..&seed=.., docs/can-bus.md),
# and hostile frames from a third node (unknown ids, wrong length or format, values out of
# range, error frames, bus-off). Asserts that the loop keeps its rate, stale data is counted
# (frames lost / late / bad), FAULT comes only when the documented threshold is crossed
# (--missing-limit consecutive cycles; bus-off), and no torque is ever non-finite.
# Usage: fault_bus.sh BUILD SOURCE BUS_PORT LCM_PORT SCENARIO
FAULT_RETRY_ON_STALL=1 . "$(dirname "$0")/fault_lib.sh" "$@"
scenario=$5
rate=1000 duration=5 limit=3 query="" inject="" expect=ok
# hostile frames from a third node: their effect on the counters and the lifecycle is what is
# tested; the loop's feedback threshold gets the margin of the other real-time runs (the
# threshold itself is tested exactly by loss10)
hostile_limit=20
case $scenario in
  loss1)           query="drop=0.01&seed=7" ;;
  loss10)          query="drop=0.10&seed=7"; expect="no feedback for 3 consecutive cycles" ;;
  loss10_tolerant) query="drop=0.10&seed=7"; limit=10 ;;
  delay)           query="delay=0.02&delay_us=3000&seed=7" ;;
  dup)             query="dup=0.05&seed=7" ;;
  unknown)         limit=$hostile_limit; inject="unknown 8000 2000" ;;
  baddlc)          limit=$hostile_limit; inject="baddlc 4000 1000" ;;
  badvalue)        limit=$hostile_limit; inject="badvalue 4000 1000" ;;
  errpassive)      limit=$hostile_limit; inject="errpassive 2000 500" ;;
  busoff)          inject="busoff"; expect="CAN bus-off" ;;
  *) echo "unknown scenario $scenario"; exit 2 ;;
esac
rt_bus=$bus${query:+?$query}
start_plant plant --watchdog 500
start_rt "$rt_bus" --start --duration $duration --priority 80 --missing-limit $limit
if [[ -n "$inject" ]]; then
  sleep 1.5
  # shellcheck disable=SC2086
  "$tests_bin/fault_inject" "$bus" $inject >"$work/inject.log" 2>&1 || fail "fault_inject failed"
  cat "$work/inject.log"
fi
wait_exit "$rt_pid" $((duration + 20)) || fail "the executive did not stop"
rc=$exit_rc
kill -TERM "$plant_pid"; wait "$plant_pid" 2>/dev/null
sed -n '/^max TCP/p; /^overruns/p; /^final state/p; /^Loop statistics/p; /^wake-up latency/p' "$work/rt.log"
run_check_log >/dev/null || fail "the LCM log is not readable to its end"
grep -E "^(states|fault_reason|fault_after|max_run_recovered|run_at_fault|cycle_gaps|nonfinite|tau_outside_active|min_window_rate|final_stats)" "$work/check.out"

lost=$(sed -n 's/.*feedback frames lost \([0-9]*\), late \([0-9]*\), bad \([0-9]*\).*/\1/p' "$work/rt.log")
late=$(sed -n 's/.*feedback frames lost \([0-9]*\), late \([0-9]*\), bad \([0-9]*\).*/\2/p' "$work/rt.log")
bad=$(sed -n 's/.*feedback frames lost \([0-9]*\), late \([0-9]*\), bad \([0-9]*\).*/\3/p' "$work/rt.log")
cycles=$(sed -n 's/^Loop statistics over [0-9.]* s (\([0-9]*\) cycles.*/\1/p' "$work/rt.log")
[[ -n "$lost" && -n "$cycles" ]] || fail "no statistics in the executive's output"
[[ "$(logval nonfinite)" == 0 ]] || fail "non-finite q, q̇ or torque in the telemetry"
[[ "$(logval tau_outside_active)" == 0 ]] || fail "torque commanded outside ACTIVE"
[[ "$(logval cycle_gaps)" == 0 ]] || echo "NOTE: $(logval cycle_gaps) cycles missing from the log (telemetry ring)"
# the loop kept its rate: it ran at least 95 % of the run's cycles (a machine stall is skipped,
# by the overrun policy, and counted)
mwr=$(logval min_window_rate)
is "$cycles" ">=" $((rate * duration * 95 / 100)) || fail "the loop lost its rate: $cycles cycles in $duration s"
frac=$(awk -v l="$lost" -v c="$cycles" 'BEGIN { printf "%.4f", l / (6 * c) }')
echo "frames lost $lost of $((6 * cycles)) ($frac), late $late, bad $bad; slowest window $mwr Hz"

if [[ "$expect" == ok ]]; then
  [[ $rc -eq 0 ]] || fail "irb140-rt exited $rc"
  grep -q "final state FAULT" "$work/rt.log" && fail "ended in FAULT"
  [[ "$(logval states)" == "INACTIVE>ACTIVE>INACTIVE" ]] || fail "lifecycle: $(logval states)"
  is "$(logval max_run_recovered)" "<" "$limit" || fail "a run of missing feedback reached the limit without a FAULT"
  err=$(sed -n 's/^max TCP position error over the program: \([0-9.]*\) um$/\1/p' "$work/rt.log")
  # missing feedback is carried forward by its velocity and the plant's periods are locked to
  # SYNC: measured 0.6-9 um for these scenarios (a stale state used as is gave 400-830 um)
  is "$err" "<=" 100 || fail "max TCP error $err um > 100 um"
else
  [[ $rc -eq 3 ]] || fail "irb140-rt exited $rc, expected 3 (FAULT)"
  reason=$(logval fault_reason)
  [[ "$reason" == *"$expect"* ]] || fail "FAULT for another reason: $reason"
  [[ "$(logval states)" == "INACTIVE>ACTIVE>FAULT"* ]] || fail "lifecycle: $(logval states)"
fi
case $scenario in
  loss1) is "$frac" ">=" 0.005 && is "$frac" "<=" 0.02 || fail "lost fraction $frac, injected 0.01" ;;
  loss10)
    # the threshold, exactly: shorter runs before were survived, the fault came on the third missing cycle
    is "$(logval max_run_recovered)" "<=" 2 || fail "a run of $(logval max_run_recovered) survived"
    [[ "$(logval run_at_fault)" == 3 ]] || fail "FAULT at a run of $(logval run_at_fault), not 3"
    is "$lost" ">" 0 || fail "nothing was lost before the fault" ;;
  loss10_tolerant) is "$frac" ">=" 0.07 && is "$frac" "<=" 0.13 || fail "lost fraction $frac, injected 0.10" ;;
  delay) is "$late" ">" 0 || fail "no late frames counted" ;;
  baddlc|badvalue) is "$bad" ">=" 1000 || fail "only $bad bad frames counted" ;;
esac
echo "PASS: $scenario${query:+ ($query)}${inject:+ (fault_inject $inject)}: ${expect/ok/no fault}"
