#!/usr/bin/env bash
# Bus faults during a lockstep run of the thesis trajectory (5 s of simulated time at 1 kHz) on
# the CANopen network (three buses, models/irb140-bus.yaml): TPDO1s (0x180 + node: status word,
# position, torque) lost, delayed or duplicated on the master's receive side of every bus (the
# user-space bus's injection, udp://G:P?drop=..&delay=..&dup=..&id=..&mask=..&seed=..,
# docs/can-bus.md), and hostile frames from another node, one after each SYNC (ids the master
# must ignore, TPDOs of the wrong length, status words that are no CiA 402 state, error frames,
# error-passive, bus-off, a drive's EMCY). Lockstep makes every count exact: the master's lost / late /
# duplicate counters must equal what the injection reports it did, the hostile frames counted
# must equal what the other node sent, FAULT comes exactly at the documented threshold
# (--missing-limit consecutive cycles of a missing TPDO; error-passive; bus-off; EMCY), no torque is
# ever non-finite, and the same seed gives the same run to the last printed digit (same_seed).
# Usage: fault_bus.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT SCENARIO
. "$(dirname "$0")/fault_lib.sh" "$@"
scenario=$5
duration=5 limit=3 query="" inject="" expect=ok
# max TCP error bounds, um: lockstep runs are exact, so each sits just above its scenario's
# figure on this network (docs/reliability.md), with 20 % for another compiler's or libm's
# rounding (1.2 x the figure, rounded up to 0.1 um). Without faults the first 5 s give 2.024 um;
# frames that never reach the controller (duplicates, hostile frames) must leave it there; a
# lost TPDO1 is carried forward by the velocity of TPDO2 (which still comes), so losses leave
# the error near the clean figure
bound=2.5
feedback="id=0x180&mask=0x780"   # the injection acts on the TPDO1s (0x181..0x186) only
case $scenario in
  loss1)           query="drop=0.01&seed=7"; bound=2.3 ;;   # 1.913 um
  loss10)          query="drop=0.10&seed=7"; expect="no feedback for 3 consecutive cycles" ;;
  loss10_tolerant) query="drop=0.10&seed=7"; limit=10; bound=7.2 ;;   # 5.935 um
  delay)           query="delay=0.02&delay_us=3000&seed=7"; bound=2.4 ;;   # 1.970 um
  dup)             query="dup=0.05&seed=7" ;;
  same_seed)       query="drop=0.01&delay=0.01&delay_us=2000&dup=0.02&seed=3"; bound=2.4 ;;   # 1.937 um
  unknown)         inject="unknown 2000 sync" ;;
  baddlc)          inject="baddlc 1000 sync" ;;
  badvalue)        inject="badvalue 1000 sync" ;;
  errpassive)      inject="errpassive 500 sync"; expect="CAN error-passive" ;;
  busoff)          inject="busoff sync"; expect="CAN bus-off" ;;
  emcy)            inject="emcy 4 sync"; expect="node 4: EMCY 0x4000" ;;
  *) echo "unknown scenario $scenario"; exit 2 ;;
esac
rt_bus=$(bus_specs "${query:+$query&$feedback}")

# one lockstep run: the executive's output in $work/rt.log, the log's analysis in $work/check.out
run_once() {
  if [[ -n "$inject" ]]; then
    # shellcheck disable=SC2086
    "$tests_bin/fault_inject" "$bus_file" "$bus" $inject >"$work/inject.log" 2>&1 &
    inject_pid=$!
    pids+=("$inject_pid")
    for _ in $(seq 50); do grep -q ready "$work/inject.log" 2>/dev/null && break; sleep 0.05; done
  fi
  [[ "$expect" != ok ]] && start_listener 120   # the master's control words at the FAULT
  start_plant plant --lockstep
  start_rt "$rt_bus" --lockstep --start --duration $duration --missing-limit $limit
  wait_exit "$rt_pid" 120 || fail "the executive did not stop"
  rc=$exit_rc
  kill -TERM "$plant_pid"; wait "$plant_pid" 2>/dev/null
  [[ "$expect" != ok ]] && stop_listener
  if [[ -n "$inject" ]]; then
    kill -0 "$inject_pid" 2>/dev/null && { kill -TERM "$inject_pid"; wait "$inject_pid" 2>/dev/null
      inconclusive "the third node had not sent all its frames when the run ended"; }
    wait "$inject_pid" || fail "fault_inject failed: $(cat "$work/inject.log")"
    cat "$work/inject.log"
  fi
  run_check_log >/dev/null || fail "the LCM log is not readable to its end"
  lockstep_stalled
}
count() { sed -n "s/.*$1 \([0-9]*\).*/\1/p" "$work/rt.log" | head -1; }

run_once
sed -n '/^max TCP/p; /^overruns/p; /^feedback dup/p; /^bus fault/p; /^final state/p; /^Loop statistics/p' "$work/rt.log"
grep -E "^(states|fault_reason|fault_after|max_run_recovered|run_at_fault|cycle_gaps|nonfinite|tau_outside_active)" "$work/check.out"
lost=$(count "feedback frames lost") late=$(count ", late") bad=$(count ", bad")
unknown=$(count "unknown id") errframes=$(count "error frames") dups=$(count "feedback duplicates")
cycles=$(sed -n 's/^Loop statistics over [0-9.]* s (\([0-9]*\) cycles.*/\1/p' "$work/rt.log")
dropped=$(count "injection: dropped") delayed=$(count "delayed") duplicated=$(count "duplicated") held=$(count "held at the end")
[[ -n "$lost" && -n "$cycles" ]] || fail "no statistics in the executive's output"
[[ "$(logval nonfinite)" == 0 ]] || fail "non-finite q, q̇ or torque in the telemetry"
[[ "$(logval tau_outside_active)" == 0 ]] || fail "torque commanded outside ACTIVE"
[[ "$(logval cycle_gaps)" == 0 ]] || fail "$(logval cycle_gaps) cycles missing from the log"
err=$(sed -n 's/^max TCP position error over the program: \([0-9.]*\) um$/\1/p' "$work/rt.log")

# the executive's counters against what the injection did (an independent count)
if [[ -n "$query" ]]; then
  dropped=${dropped:-0} delayed=${delayed:-0} duplicated=${duplicated:-0} held=${held:-0}
  [[ $lost -eq $((dropped + delayed)) ]] || fail "lost $lost, but the injection dropped $dropped and delayed $delayed"
  [[ $late -eq $((delayed - held)) ]] || fail "late $late, but the injection delayed $delayed ($held still held)"
  [[ $dups -eq $duplicated ]] || fail "duplicates $dups, but the injection duplicated $duplicated"
  frac=$(awk -v l="$dropped" -v c="$cycles" 'BEGIN { printf "%.4f", l / (6 * c) }')
  echo "frames dropped $dropped of $((6 * cycles)) ($frac), delayed $delayed, duplicated $duplicated: counted lost $lost, late $late, duplicates $dups"
fi
# the hostile frames counted against what the third node sent
if [[ -n "$inject" && "$scenario" != busoff && "$scenario" != emcy ]]; then
  sent=$(sed -n 's/^fault_inject [a-z]*: sent \([0-9]*\).*/\1/p' "$work/inject.log")
  case $scenario in
    unknown) got=$unknown  # only those the executive's filters let through reach it
             sent=$(sed -n 's/.*of them \([0-9]*\) pass the executive.s filters.*/\1/p' "$work/inject.log") ;;
    baddlc|badvalue) got=$bad ;;
    errpassive) got=$errframes ;;
  esac
  [[ "$got" -eq "$sent" ]] || fail "$scenario: counted $got of the $sent frames sent"
  [[ "$lost" -eq 0 && "$late" -eq 0 ]] || fail "hostile frames cost feedback: lost $lost, late $late"
fi

if [[ "$expect" == ok ]]; then
  [[ $rc -eq 0 ]] || fail "irb140-rt exited $rc"
  [[ "$(logval states)" == "INACTIVE>ACTIVE>INACTIVE" ]] || fail "lifecycle: $(logval states)"
  is "$(logval max_run_recovered)" "<" "$limit" || fail "a run of missing feedback reached the limit without a FAULT"
  is "$err" "<=" "$bound" || fail "max TCP error $err um > $bound um"
else
  [[ $rc -eq 3 ]] || fail "irb140-rt exited $rc, expected 3 (FAULT)"
  reason=$(logval fault_reason)
  [[ "$reason" == *"$expect"* ]] || fail "FAULT for another reason: $reason"
  [[ "$(logval states)" == "INACTIVE>ACTIVE>FAULT"* ]] || fail "lifecycle: $(logval states)"
  # the reaction: quick stop (6040h = 0x0002) after enable operation on every axis, no torque with it
  for n in 1 2 3 4 5 6; do
    line=$(grep "^node $n " "$work/listen.out")
    [[ "$line" == *"0x000f 0x0002"* ]] || fail "drive $n: no quick stop after operation: $line"
  done
  grep -q "nonzero_target_in_quick_stop 0" "$work/listen.out" || fail "torque commanded together with quick stop"
  echo "quick stop on every axis: $(grep -c '0x000f 0x0002' "$work/listen.out") of 6 drives"
fi
case $scenario in
  loss1) is "$frac" ">=" 0.005 && is "$frac" "<=" 0.02 || fail "dropped fraction $frac, asked 0.01" ;;
  loss10)
    # the threshold, exactly: shorter runs before were survived, the fault came on the third missing cycle
    is "$(logval max_run_recovered)" "<=" 2 || fail "a run of $(logval max_run_recovered) survived"
    [[ "$(logval run_at_fault)" == 3 ]] || fail "FAULT at a run of $(logval run_at_fault), not 3"
    is "$lost" ">" 0 || fail "nothing was lost before the fault" ;;
  loss10_tolerant) is "$frac" ">=" 0.07 && is "$frac" "<=" 0.13 || fail "dropped fraction $frac, asked 0.10" ;;
  delay) is "$late" ">" 0 || fail "no late frames counted" ;;
  dup) is "$dups" ">" 0 || fail "no duplicates counted" ;;
  same_seed)
    # the same seed again: the same faults, counts and errors, to the last printed digit
    summary() { grep -E "^(max TCP|overruns|feedback dup|bus fault|final state)|^[0-9]+ +|^all " "$work/rt.log"; }
    first=$(summary)
    run_once
    second=$(summary)
    [[ "$first" == "$second" ]] || fail "the same seed gave another run: $(diff <(echo "$first") <(echo "$second"))"
    echo "the same seed twice: $(wc -l <<<"$first") summary lines equal, max TCP error $err um both times" ;;
esac
echo "PASS: $scenario${query:+ ($query)}${inject:+ (fault_inject $inject)}: ${expect/ok/no fault}"
