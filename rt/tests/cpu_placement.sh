#!/usr/bin/env bash
# With --cpu N the executive's loop thread runs on CPU N alone and its other threads keep off
# it; with --cpu-latency 0 it holds /dev/cpu_dma_latency at 0 while it runs and lets go at exit.
# Usage: cpu_placement.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT   (exit 77 = skipped: fewer than 2 CPUs)
. "$(dirname "$0")/fault_lib.sh" "$@"
allowed=$(taskset -pc $$ | sed 's/.*: //')
ncpu=$(nproc)
[[ $ncpu -ge 2 ]] || { echo "SKIP: $ncpu CPU(s) allowed ($allowed): nothing to keep off"; exit 77; }
# the loop's CPU: the highest allowed one
loop_cpu=$(tr ',' '\n' <<<"$allowed" | awk -F- '{ hi = ($2 == "" ? $1 : $2); if (hi > m) m = hi } END { print m + 0 }')
qos=()
qos_before=""
if [[ -w /dev/cpu_dma_latency ]]; then
  qos=(--cpu-latency 0)
  qos_before=$(od -An -td4 /dev/cpu_dma_latency | tr -d ' ')
fi
start_plant plant --lockstep
start_rt "$bus" --lockstep --priority 0 --start --exit-when-done --cpu "$loop_cpu" "${qos[@]}"
rt=$rt_pid
fail=0 seen=0 qos_during=""
for _ in $(seq 200); do
  loop_task=""
  for t in /proc/$rt/task/*; do
    [[ "$(cat "$t/comm" 2>/dev/null)" == irb140-loop ]] && loop_task=$t
  done
  if [[ -n "$loop_task" ]]; then
    sleep 0.2 # past the loop's start: every thread there is
    [[ ${#qos[@]} -gt 0 ]] && qos_during=$(od -An -td4 /dev/cpu_dma_latency | tr -d ' ')
    for t in /proc/$rt/task/*; do
      name=$(cat "$t/comm" 2>/dev/null) || continue
      list=$(awk '/^Cpus_allowed_list:/ {print $2}' "$t/status")
      echo "thread $name (${t##*/}): CPUs $list"
      if [[ $name == irb140-loop ]]; then
        [[ "$list" == "$loop_cpu" ]] || { echo "FAIL: the loop thread may run on $list, not only on $loop_cpu"; fail=1; }
      else
        in=$(tr ',' '\n' <<<"$list" | awk -F- -v c="$loop_cpu" '{ hi = ($2 == "" ? $1 : $2); if (c >= $1 && c <= hi) f = 1 } END { print f + 0 }')
        [[ $in == 0 ]] || { echo "FAIL: thread $name may run on the loop's CPU $loop_cpu ($list)"; fail=1; }
      fi
    done
    seen=1
    break
  fi
  sleep 0.01
done
wait "$rt"; rc=$?
cat "$work/rt.log"
[[ $seen == 1 ]] || { echo "FAIL: no thread named irb140-loop seen"; exit 1; }
[[ $rc -eq 0 ]] || { echo "FAIL: exit $rc"; exit 1; }
if [[ ${#qos[@]} -gt 0 ]]; then
  qos_after=$(od -An -td4 /dev/cpu_dma_latency | tr -d ' ')
  echo "/dev/cpu_dma_latency: before $qos_before, during $qos_during, after $qos_after us"
  [[ "$qos_during" == 0 ]] || { echo "FAIL: /dev/cpu_dma_latency was $qos_during during the run, not 0"; fail=1; }
  [[ "$qos_after" == "$qos_before" ]] || { echo "FAIL: /dev/cpu_dma_latency $qos_after after the run, $qos_before before"; fail=1; }
else
  echo "NOTE: /dev/cpu_dma_latency not writable here (not root): the latency request is not checked"
fi
[[ $fail == 0 ]] || exit 1
echo "PASS: loop on CPU $loop_cpu alone, the other threads off it"
