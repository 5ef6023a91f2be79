#!/usr/bin/env bash
# The thesis trajectory in lockstep with irb140-rt-alloccheck; prints its allocation count.
# Usage: alloc_run.sh BUILD SOURCE BUS_PORT LCM_PORT
set -u
build=$1 source=$2
bus="udp://239.255.40.1:$3"
lcm="udpm://239.255.76.67:$4?ttl=0"
"$build/plant_ode/irb140-plant" --bus "$bus" --lockstep -m "$source/models/irb140.yaml" \
  -d "$source/models/irb140-drives.yaml" >/dev/null 2>&1 &
plant=$!
trap 'kill -TERM $plant 2>/dev/null; wait $plant 2>/dev/null' EXIT
sleep 0.3
timeout 120 "$build/rt/irb140-rt-alloccheck" --bus "$bus" --lcm "$lcm" --lockstep --start --exit-when-done \
  --priority 0 -q 2>&1 | grep -E "program|max TCP|final state|allocator"
