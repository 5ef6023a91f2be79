#!/usr/bin/env bash
# Started as root with --user nobody, the executive leaves root after its real-time setup:
# the running process's uids are nobody's, it cannot regain root, and the run is unaffected.
# Usage: drop_root.sh BUILD SOURCE BUS_PORT LCM_PORT   (exit 77 = skipped: not root)
set -u
build=$1 source=$2
bus="udp://239.255.40.1:$3"
lcm="udpm://239.255.76.67:$4?ttl=0"
[[ $(id -u) -eq 0 ]] || { echo "SKIP: not running as root, nothing to drop"; exit 77; }
nobody=$(id -u nobody 2>/dev/null) || { echo "SKIP: no user nobody"; exit 77; }
work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; wait "$p" 2>/dev/null; done; rm -rf "$work"' EXIT
"$build/plant_ode/irb140-plant" --bus "$bus" --lockstep -m "$source/models/irb140.yaml" \
  -d "$source/models/irb140-drives.yaml" >/dev/null 2>&1 &
pids+=($!)
sleep 0.3
"$build/rt/irb140-rt" --bus "$bus" --lcm "$lcm" --lockstep --priority 0 --start --exit-when-done -q \
  --user nobody --log "$work/run.lcm" >"$work/rt.log" 2>&1 &
rt=$!
pids+=($rt)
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
