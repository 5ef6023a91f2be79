#!/usr/bin/env bash
# Started as root with --user nobody, the executive leaves root after its real-time setup:
# the running process's uids are nobody's, it cannot regain root, and the run is unaffected.
# Usage: drop_root.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT   (exit 77 = skipped: not root)
. "$(dirname "$0")/fault_lib.sh" "$@"
[[ $(id -u) -eq 0 ]] || { echo "SKIP: not running as root, nothing to drop"; exit 77; }
nobody=$(id -u nobody 2>/dev/null) || { echo "SKIP: no user nobody"; exit 77; }
start_plant plant --lockstep
start_rt "$bus" --lockstep --priority 0 --start --exit-when-done --user nobody
rt=$rt_pid
uids=""
for _ in $(seq 100); do
  uids=$(awk '/^Uid:/ {print $2, $3, $4, $5}' "/proc/$rt/status" 2>/dev/null)
  [[ "$uids" == "$nobody $nobody $nobody $nobody" ]] && break
  sleep 0.02
done
wait "$rt"; rc=$?
cat "$work/rt.log"
[[ "$uids" == "$nobody $nobody $nobody $nobody" ]] || { echo "FAIL: uids of the running executive: '$uids'"; exit 1; }
[[ $rc -eq 0 ]] || { echo "FAIL: exit $rc"; exit 1; }
grep -q "dropped root: running as nobody" "$work/rt.log" || { echo "FAIL: no drop reported"; exit 1; }
grep -q "final state INACTIVE" "$work/rt.log" || { echo "FAIL: did not end INACTIVE"; exit 1; }
[[ -s "$work/run.lcm" ]] || { echo "FAIL: the LCM log opened before the drop is empty"; exit 1; }
echo "PASS: uids $uids during the run"
