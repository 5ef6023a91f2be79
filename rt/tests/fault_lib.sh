#!/usr/bin/env bash
# Shared by the fault-injection scripts (rt/tests/faults.cmake) and the executive's other
# process-level tests: the CiA 301/402 network of models/irb140-bus.yaml on private
# user-space bus ports (its buses A, B, C; given explicitly, whatever irb140-rt's default
# protocol), an LCM port, plant and executive start, process bookkeeping with cleanup on
# every exit, and small assertions.
# Usage (sourced): . fault_lib.sh BUILD SOURCE BUS_PORT_A,BUS_PORT_B,BUS_PORT_C LCM_PORT
set -u
# A real-time run on a shared machine can be stopped by the machine itself: scripts that set
# FAULT_RETRY_ON_STALL run under stall.sh's policy (a stalled failure is run once more, then
# INCONCLUSIVE, exit 77).
if [[ -n "${FAULT_RETRY_ON_STALL:-}" && -z "${FAULT_CHILD:-}" ]]; then
  . "$(dirname "$0")/stall.sh"
  child() { FAULT_CHILD=1 "$0" "$@"; }
  with_stall_policy child "$@"
  exit $?
fi
build=$1 source=$2
bus_file="$source/models/irb140-bus.yaml"
IFS=, read -r -a bus_ports <<<"$3"
[[ ${#bus_ports[@]} -eq 3 ]] || { echo "FAIL: three bus ports (A,B,C of $bus_file) expected, got '$3'"; exit 2; }
# bus_specs QUERY : the three buses' specs, each with the user-space bus's query (fault
# injection on that handle's receive side, docs/can-bus.md) when QUERY is not empty
bus_specs() {
  local p out=""
  for p in "${bus_ports[@]}"; do out+="${out:+,}udp://239.255.40.1:$p${1:+?$1}"; done
  echo "$out"
}
bus=$(bus_specs "")
lcm="udpm://239.255.76.67:$4?ttl=0"
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  if [[ -n "${FAULT_KEEP:-}" ]]; then echo "work kept: $work"; else rm -rf "$work"; fi   # FAULT_KEEP=1: keep the logs
}
trap cleanup EXIT
tests_bin="$build/rt/tests"
fail() {
  echo "FAIL: $*"
  for f in "$work"/*.log; do [[ -f "$f" ]] && { echo "--- $(basename "$f"):"; tail -40 "$f"; }; done
  exit 1
}
skip() { echo "SKIP: $*"; exit 77; }
inconclusive() { echo "INCONCLUSIVE: $*"; exit 77; }
# lockstep_stalled : a lockstep run whose plant did not answer within the guard deadline was
# stopped by the machine (the counts are then not the injection's alone): inconclusive
lockstep_stalled() {
  local n
  n=$(sed -n 's/.*lockstep timeouts \([0-9]*\).*/\1/p' "$work/rt.log" | head -1)
  [[ "${n:-0}" -eq 0 ]] || inconclusive "the plant did not answer $n SYNCs within the lockstep guard (200 ms)"
}
cmd() { "$build/rt/irb140-cmd" --lcm "$lcm" --timeout 3 "$@"; }
# real-time runs: the plant SCHED_FIFO 70 when allowed (below the loop's 80)
chrt_plant=()
chrt -f 70 true 2>/dev/null && chrt_plant=(chrt -f 70)

# start_plant NAME ARGS... : the plant's six CiA 402 drives on the private buses, pid in $plant_pid
start_plant() {
  local name=$1; shift
  local rt=("${chrt_plant[@]}")
  [[ " $* " == *" --lockstep "* ]] && rt=()
  "${rt[@]}" "$build/plant_ode/irb140-plant" --bus-file "$bus_file" --bus "$bus" -m "$source/models/irb140.yaml" \
    -d "$source/models/irb140-drives.yaml" "$@" >"$work/$name.log" 2>&1 &
  plant_pid=$!
  pids+=("$plant_pid")
  sleep 0.3
}
# start_rt BUSES ARGS... : the executive as CANopen master (the buses' specs given: they may
# carry fault injection), pid in $rt_pid
start_rt() {
  local b=$1; shift
  local prio=()
  [[ " $* " == *" --lockstep "* ]] && prio=(--priority 0)
  "$build/rt/irb140-rt" --bus-file "$bus_file" --bus "$b" --lcm "$lcm" --log "$work/run.lcm" -q "${prio[@]}" "$@" >"$work/rt.log" 2>&1 &
  rt_pid=$!
  pids+=("$rt_pid")
}
# start_listener SECONDS : CAN listener on all buses (RPDO control words, EMCY), output in $work/listen.out
start_listener() {
  "$tests_bin/fault_inject" "$bus_file" "$bus" listen "$1" >"$work/listen.out" 2>&1 &
  listen_pid=$!
  pids+=("$listen_pid")
  for _ in $(seq 50); do grep -q listening "$work/listen.out" 2>/dev/null && break; sleep 0.05; done
}
# (not in a command substitution: wait must run in this shell)
stop_listener() { kill -TERM "$listen_pid" 2>/dev/null; wait "$listen_pid" 2>/dev/null; }
# wait_status PATTERN SECONDS : poll irb140-cmd status until it matches
wait_status() {
  local want=$1 t=$2 s=""
  local end=$((SECONDS + t))
  while ((SECONDS < end)); do
    s=$(cmd status 2>/dev/null) && [[ "$s" == *"$want"* ]] && { echo "$s"; return 0; }
    sleep 0.1
  done
  echo "$s"
  return 1
}
# wait_exit PID SECONDS : wait for a process to end; its status in $exit_rc
wait_exit() {
  local p=$1 t=$2
  for _ in $(seq $((t * 10))); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$p" 2>/dev/null && return 1
  wait "$p"; exit_rc=$?
  return 0
}
# logval KEY : a value from check_log's output in $work/check.out
logval() { sed -n "s/^$1 //p" "$work/check.out" | head -1; }
run_check_log() { "$tests_bin/check_log" "$work/run.lcm" >"$work/check.out" 2>&1; local rc=$?; cat "$work/check.out"; return $rc; }
# awk comparison: check "A <= B" etc.
is() { awk -v a="$1" -v b="$3" -v op="$2" 'BEGIN { if (op=="<=") exit !(a<=b); if (op==">=") exit !(a>=b); if (op=="<") exit !(a<b); if (op==">") exit !(a>b); if (op=="==") exit !(a==b); exit 1 }'; }
