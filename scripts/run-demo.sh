#!/usr/bin/env bash
# The whole system with one command: the ODE plant's six CiA 402 drives and the control
# executive as their CANopen master, on the arm's network (models/irb140-bus.yaml: three
# user-space CAN buses, udp://239.255.40.1:47000-47002, python-can's udp_multicast format),
# LCM telemetry with ttl=0, the thesis test trajectory with CTC ω = 100 in CST; prints the
# boot, a table per move and the loop statistics, and leaves an LCM log of the run. Ctrl-C
# stops both daemons cleanly.
#
# Usage: scripts/run-demo.sh [--controller ctc|pid|pdg] [--omega W] [--profile ideal|realistic]
#                            [--mode CST|CSP|CSV] [--bus SPEC,SPEC,SPEC] [--program FILE]
#                            [--realtime] [--log FILE] [--build DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
controller=ctc omega=100 profile=ideal program="" realtime=0 mode="" bus=""
log="$here/build/runs/demo-$(date +%Y%m%d-%H%M%S).lcm"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --controller) controller=$2; shift 2 ;;
    --omega) omega=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    --program) program=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --bus) bus=$2; shift 2 ;;
    --realtime) realtime=1; shift ;;
    --log) log=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run-demo: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
mkdir -p "$(dirname "$log")"

plant_args=(-m "$here/models/irb140.yaml" -d "$here/models/irb140-drives.yaml" -p "$profile")
rt_args=(--controller "$controller" --omega "$omega" --drives "$here/models/irb140-drives.yaml" --profile "$profile"
         --start --exit-when-done --log "$log" -q)
[[ -n "$program" ]] && rt_args+=(--program "$program")
[[ -n "$mode" ]] && rt_args+=(--mode "$mode")
[[ -n "$bus" ]] && { plant_args+=(--bus "$bus"); rt_args+=(--bus "$bus"); }
chrt_plant=()
if [[ $realtime -eq 1 ]]; then
  plant_args+=(--sync-timeout 100)
  rt_args+=(--missing-limit 10)
  chrt -f 70 true 2>/dev/null && chrt_plant=(chrt -f 70)
else
  # lockstep: one plant period per SYNC, deterministic, as fast as the two processes go
  plant_args+=(--lockstep)
  rt_args+=(--lockstep --priority 0)
fi

plant_pid=""
stop() {
  if [[ -n "$plant_pid" ]] && kill -0 "$plant_pid" 2>/dev/null; then
    kill -TERM "$plant_pid"; wait "$plant_pid" 2>/dev/null || true
  fi
}
trap stop EXIT
trap 'kill -INT "${rt_pid:-0}" 2>/dev/null || true' INT TERM

echo "== irb140 demo: $controller, plant profile $profile, $([[ $realtime -eq 1 ]] && echo "real time" || echo lockstep)"
# the plant in its own session: a Ctrl-C reaches the executive, which disables the drives
# first; the plant is stopped after it
setsid "${chrt_plant[@]}" "$build/plant_ode/irb140-plant" "${plant_args[@]}" &
plant_pid=$!
sleep 0.3
"$build/rt/irb140-rt" "${rt_args[@]}" &
rt_pid=$!
set +e
wait "$rt_pid"; rc=$?
# a Ctrl-C interrupts the first wait: wait again for the executive's clean exit
kill -0 "$rt_pid" 2>/dev/null && { wait "$rt_pid"; rc=$?; }
set -e
stop
echo
echo "LCM log of the run: $log"
exit $rc
