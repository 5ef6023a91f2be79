#!/usr/bin/env bash
# CPU stress on the other core (stress-ng --cpu 1 --taskset 1) during a real-time run with the
# loop pinned to CPU 0 at SCHED_FIFO 80: overruns are counted and reported (output and
# IRB140_LOOP_STATS), the run ends without a FAULT, the tracking stays within the real-time bound.
# Usage: fault_stress.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT
FAULT_RETRY_ON_STALL=1 . "$(dirname "$0")/fault_lib.sh" "$@"
command -v stress-ng >/dev/null || skip "stress-ng is not installed (scripts/deps/fuzz.txt)"
[[ $(nproc) -ge 2 ]] || skip "needs two CPUs"
stress-ng --cpu 1 --taskset 1 --cpu-method matrixprod --timeout 12s >"$work/stress.log" 2>&1 &
pids+=($!)
sleep 0.5
start_plant plant --sync-timeout 500
start_rt "$bus" --start --duration 6 --priority 80 --cpu 0 --missing-limit 20
wait_exit "$rt_pid" 30 || fail "the executive did not stop"
rc=$exit_rc
sed -n '/^max TCP/p; /^wake-up/p; /^period jitter/p; /^overruns/p; /^final state/p' "$work/rt.log"
[[ $rc -eq 0 ]] || fail "irb140-rt exited $rc"
grep -q "final state INACTIVE" "$work/rt.log" || fail "did not end INACTIVE"
run_check_log >/dev/null || fail "the LCM log is not readable to its end"
[[ "$(logval states)" == "INACTIVE>ACTIVE>INACTIVE" ]] || fail "lifecycle: $(logval states)"
[[ "$(logval nonfinite)" == 0 ]] || fail "non-finite values"
stats=$(logval final_stats)
[[ "$stats" == overruns* ]] || fail "no whole-run statistics on IRB140_LOOP_STATS"
over_out=$(sed -n 's/^overruns \([0-9]*\) .*/\1/p' "$work/rt.log")
over_log=$(awk '{ print $2 }' <<<"$stats")
[[ "$over_out" == "$over_log" ]] || fail "overruns: output $over_out, log $over_log"
err=$(sed -n 's/^max TCP position error over the program: \([0-9.]*\) um$/\1/p' "$work/rt.log")
# a correct run gives the lockstep figure, 2.772 um, and up to 23.7 um with the machine's
# hiccups short of a stall (rt/CMakeLists.txt); a stall makes the run inconclusive (stall.sh);
# a stale position used as is gives 150-400 um
is "$err" "<=" 50 || fail "max TCP error $err um > 50 um"
echo "PASS: under stress-ng on CPU 1: overruns $over_out (reported on IRB140_LOOP_STATS), no FAULT, max TCP error $err um"
