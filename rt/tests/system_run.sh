#!/usr/bin/env bash
# One whole-system run for ctest: the plant and the executive as separate processes on a
# private user-space bus and LCM port; both are stopped on exit, also on failure.
# Usage: system_run.sh BUILD SOURCE BUS_PORT[,PORT...] LCM_PORT MAX_ERROR_UM PLANT_ARGS -- RT_ARGS...
# The network is the built-in one (or --bus-file's) of three buses: one user-space bus per
# port given, or with one port the groups 239.255.40.1-3 on it (a user-space bus is its
# group:port, and each handle binds its group). With --private-protocol: one bus, the port.
# Passes when the executive exits 0, the program completed, and the max TCP error <= MAX_ERROR_UM.
set -u
build=$1 source=$2 bus_ports=$3 lcm_port=$4 max_um=$5 plant_args=$6
shift 6
[[ "${1:-}" == "--" ]] && shift
bus=""
IFS=, read -r -a ports <<<"$bus_ports"
if [[ ${#ports[@]} -eq 1 && "$plant_args" != *--private-protocol* ]]; then
  bus="udp://239.255.40.1:${ports[0]},udp://239.255.40.2:${ports[0]},udp://239.255.40.3:${ports[0]}"
else
  for p in "${ports[@]}"; do bus+="${bus:+,}udp://239.255.40.1:$p"; done
fi
lcm="udpm://239.255.76.67:$lcm_port?ttl=0"
work=$(mktemp -d)
plant_pid=""
cleanup() {
  [[ -n "$plant_pid" ]] && kill -TERM "$plant_pid" 2>/dev/null && wait "$plant_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

# In real time the plant is a real-time process too: SCHED_FIFO below the executive when allowed.
chrt=()
if [[ "$plant_args" != *--lockstep* ]] && chrt -f 70 true 2>/dev/null; then chrt=(chrt -f 70); fi

run_once() {
  # shellcheck disable=SC2086
  "${chrt[@]}" "$build/plant_ode/irb140-plant" --bus "$bus" -m "$source/models/irb140.yaml" \
    -d "$source/models/irb140-drives.yaml" $plant_args >"$work/plant.log" 2>&1 &
  plant_pid=$!
  sleep 0.3
  timeout 300 "$build/rt/irb140-rt" --bus "$bus" --lcm "$lcm" --priority 0 --start --exit-when-done -q "$@" \
    >"$work/rt.log" 2>&1
  rc=$?
  kill -TERM "$plant_pid" 2>/dev/null; wait "$plant_pid" 2>/dev/null; plant_pid=""
  cat "$work/rt.log"
  grep "^irb140-plant: stalled" "$work/plant.log"
  if [[ $rc -ne 0 ]]; then echo "FAIL: irb140-rt exited $rc"; echo "--- plant:"; cat "$work/plant.log"; return 1; fi
  grep -q "program completed" "$work/rt.log" || { echo "FAIL: the program did not complete"; return 1; }
  grep -q "final state FAULT" "$work/rt.log" && { echo "FAIL: ended in FAULT"; return 1; }
  err=$(sed -n 's/^max TCP position error over the program: \([0-9.]*\) um$/\1/p' "$work/rt.log")
  [[ -n "$err" ]] || { echo "FAIL: no error figure in the output"; return 1; }
  awk -v e="$err" -v m="$max_um" 'BEGIN { exit !(e <= m) }' || { echo "FAIL: max TCP error $err um > $max_um um"; return 1; }
  # in real time the loop holds its rate: every period of the run is accounted for, run or
  # skipped (a skipped one is a stall, counted), whatever the machine did
  if [[ "$plant_args" != *--lockstep* ]]; then
    read -r secs cycles rate < <(sed -n 's/^Loop statistics over \([0-9.]*\) s (\([0-9]*\) cycles at \([0-9.]*\) Hz.*/\1 \2 \3/p' "$work/rt.log")
    skipped=$(sed -n 's/^overruns [0-9]* (cycles skipped \([0-9]*\)).*/\1/p' "$work/rt.log")
    [[ -n "$cycles" && -n "$skipped" ]] || { echo "FAIL: no loop statistics"; return 1; }
    awk -v s="$secs" -v c="$cycles" -v k="$skipped" -v r="$rate" 'BEGIN { n = s * r; exit !(c + k >= n - 2 && c + k <= n + 2) }' ||
      { echo "FAIL: $cycles cycles run + $skipped skipped in $secs s at $rate Hz: periods lost or added"; return 1; }
  fi
  # in real time no cycle may start before its deadline (with --wake-early: the spin ends on it)
  wmin=$(awk '/^wake-up latency/ {print $4; exit}' "$work/rt.log")
  if [[ -n "$wmin" ]] && ! awk -v w="$wmin" 'BEGIN { exit !(w >= 0) }'; then
    echo "FAIL: a cycle started $wmin us after (i.e. before) its deadline"; return 1
  fi
  return 0
}

. "$(dirname "$0")/stall.sh"
if [[ "$plant_args" == *--lockstep* ]]; then
  run_once "$@" || exit 1
else
  # a real-time run stopped by the machine itself is inconclusive, not a fail (stall.sh)
  with_stall_policy run_once "$@"; rc=$?
  [[ $rc -eq 0 ]] || exit $rc
  err=$(sed -n 's/^max TCP position error over the program: \([0-9.]*\) um$/\1/p' "$work/rt.log")
fi
echo "PASS: max TCP error $err um <= $max_um um"
