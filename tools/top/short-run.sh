#!/usr/bin/env bash
# A short whole-system run for the monitoring tests: the ODE plant and the executive in
# lockstep on their own bus and LCM ports (so tests can run in parallel), the thesis program
# once, optionally an LCM log of it.
# Usage: short-run.sh BUILD_DIR MODELS_DIR BUS_PORT LCM_PORT [LOG] [-- more irb140-rt options]
set -euo pipefail
build=${1:?build dir}; models=${2:?models dir}; bus_port=${3:?bus port}; lcm_port=${4:?lcm port}
shift 4
log=""
if [[ $# -gt 0 && "$1" != "--" ]]; then log=$1; shift; fi
[[ "${1:-}" == "--" ]] && shift
# the built-in CANopen network: its three buses as the groups 239.255.40.1-3 on one port
bus="udp://239.255.40.1:$bus_port,udp://239.255.40.2:$bus_port,udp://239.255.40.3:$bus_port"
url="udpm://239.255.76.67:$lcm_port?ttl=0"
"$build/plant_ode/irb140-plant" --bus "$bus" --lockstep -m "$models/irb140.yaml" -d "$models/irb140-drives.yaml" &
plant=$!
trap 'kill $plant 2>/dev/null || true; wait $plant 2>/dev/null || true' EXIT
args=(--bus "$bus" --lockstep --start --exit-when-done --priority 0 --lcm "$url" -q)
[[ -n "$log" ]] && args+=(--log "$log")
"$build/rt/irb140-rt" "${args[@]}" "$@" >/dev/null
