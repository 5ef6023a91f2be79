#!/usr/bin/env bash
# The executive's reaction to a stall of its own loop (docs/executive.md, "Stalls"), forced:
# the executive is stopped (SIGSTOP) mid-trajectory and continued, as a kernel without
# PREEMPT_RT sometimes deschedules a loop thread for 5-20 ms.
#  1. 20 ms, shorter than the drives' SYNC timeout (500 ms here): ride-through. The
#     missing-feedback limit counts cycles run, so no FAULT; the run completes and its summary
#     names the stall (how long, which move) and says that move's figures are the machine's.
#  2. 60 ms, longer than the drives' SYNC timeout (10 ms here; the master heartbeat's 100 ms is
#     not reached): the drives fault with EMCY 0x8100 (CiA 301: SYNC timeout) and brake, the
#     executive goes to FAULT for it and reports the stall.
# Usage: fault_stall.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT
FAULT_RETRY_ON_STALL=1 . "$(dirname "$0")/fault_lib.sh" "$@"
# stall_run SYNC_TIMEOUT_MS STALL_S : a real-time run stopped for STALL_S s after 1 s of the program
stall_run() {
  start_plant plant --sync-timeout "$1"
  start_rt "$bus" --start --duration 4 --priority 80
  wait_status "ACTIVE running" 20 >/dev/null || fail "the program did not start"
  sleep 1
  kill -STOP "$rt_pid"; sleep "$2"; kill -CONT "$rt_pid"
  wait_exit "$rt_pid" 30 || fail "the executive did not stop"
  kill -TERM "$plant_pid"; wait "$plant_pid" 2>/dev/null
  longest=$(sed -n 's/^loop stalls [0-9]* .*, longest \([0-9.]*\) ms.*/\1/p' "$work/rt.log")
  [[ -n "$longest" ]] || fail "the summary reports no loop stall after a SIGSTOP of $2 s"
  is "$longest" ">=" "$(awk -v s="$2" 'BEGIN { print s * 1e3 }')" || fail "longest stall $longest ms, stopped for $2 s"
  grep -q '^STALL in move [0-9]* "' "$work/rt.log" || fail "no move named as spoiled by the stall"
  sed -n '/^loop stalls/p; /^STALL/p; /^final state/p' "$work/rt.log"
}

stall_run 500 0.02
[[ $exit_rc -eq 0 ]] || fail "ride-through: irb140-rt exited $exit_rc"
grep -q "final state INACTIVE" "$work/rt.log" || fail "ride-through: did not end INACTIVE"
echo "ride-through: a 20 ms stop reported as a $longest ms stall, no FAULT"

stall_run 10 0.06
[[ $exit_rc -eq 3 ]] || fail "SYNC timeout: irb140-rt exited $exit_rc, expected 3 (FAULT)"
grep -q "final state FAULT: .*0x8100" "$work/rt.log" || fail "SYNC timeout: no FAULT for the drives' SYNC timeout EMCY: $(grep 'final state' "$work/rt.log")"
echo "SYNC timeout: a 60 ms stop reported as a $longest ms stall; the drives' SYNC timeout faulted them, FAULT"
echo "PASS: loop stalls ridden through below the drives' SYNC timeout, FAULT above it, reported both times"
