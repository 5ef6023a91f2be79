#!/usr/bin/env bash
# SIGTERM / SIGINT to each daemon mid-trajectory: the executive disables every drive first
# (its last control word to each is shutdown 0x0006, after enable operation), exits 0, and its
# LCM log reads to the end with the final status last; the plant then exits 0 on the other
# signal with a complete ground-truth file whose last row has every brake engaged.
# Usage: fault_signals.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT lockstep|realtime
FAULT_RETRY_ON_STALL=1 . "$(dirname "$0")/fault_lib.sh" "$@"
mode=$5
if [[ $mode == lockstep ]]; then plant_args=(--lockstep --inner-step 2e-5); rt_args=(--lockstep --priority 0)
else plant_args=(--sync-timeout 500); rt_args=(--priority 80 --missing-limit 20); fi
for pair in TERM:INT INT:TERM; do
  rt_sig=${pair%%:*} plant_sig=${pair##*:}
  rm -f "$work/run.lcm" "$work/truth.txt"
  start_listener 60
  start_plant plant "${plant_args[@]}" --truth "$work/truth.txt"
  start_rt "$bus" --start "${rt_args[@]}"
  wait_status "ACTIVE running" 30 >/dev/null || fail "the program did not start"
  sleep 0.5
  kill -"$rt_sig" "$rt_pid"
  wait_exit "$rt_pid" 10 || fail "the executive did not exit on SIG$rt_sig"
  [[ $exit_rc -eq 0 ]] || fail "executive exit status $exit_rc on SIG$rt_sig"
  sleep 0.3
  stop_listener; listen=$(cat "$work/listen.out")
  kill -"$plant_sig" "$plant_pid"
  wait_exit "$plant_pid" 10 || fail "the plant did not exit on SIG$plant_sig"
  [[ $exit_rc -eq 0 ]] || fail "plant exit status $exit_rc on SIG$plant_sig"
  grep -q "final state INACTIVE" "$work/rt.log" || fail "final state is not INACTIVE"
  for n in 1 2 3 4 5 6; do
    line=$(grep "^node $n " <<<"$listen")
    [[ "$line" == *"0x000f 0x0006 last 0x0006"* ]] || fail "drive $n not disabled last: $line"
  done
  run_check_log >/dev/null || fail "the LCM log is not readable to its end"
  [[ "$(logval complete)" == 1 && "$(logval order_ok)" == 1 ]] || fail "log incomplete or out of order"
  [[ "$(logval last_channel)" == IRB140_EXEC_STATUS ]] || fail "last event on $(logval last_channel)"
  [[ "$(logval states)" == "INACTIVE>ACTIVE>INACTIVE" ]] || fail "lifecycle: $(logval states)"
  last=$(grep -v '^#' "$work/truth.txt" | tail -1)
  nf=$(awk '{ print NF }' <<<"$last"); brakes=$(awk '{ print $NF }' <<<"$last")
  [[ "$nf" == 38 && "$brakes" == 63 ]] || fail "truth file's last row: $nf fields, brakes $brakes"
  echo "SIG$rt_sig to irb140-rt: exit 0, drives disabled last, log complete ($(logval events) events, last $(logval last_channel)); SIG$plant_sig to irb140-plant: exit 0, truth complete, brakes engaged"
  pids=()
done
echo "PASS: $mode: clean stops on SIGTERM and SIGINT"
