#!/usr/bin/env bash
# Where a periodic thread's wake-up latency goes: records the scheduler, timer and interrupt
# events of one CPU with ftrace while COMMAND runs, then splits each cycle's latency into
# "interrupt lateness" (the timer interrupt came late) and "interrupt -> running" (the thread
# got the CPU late), with the worst cycles and what ran before them (scripts/trace_wakeup.py).
#
# Usage: scripts/trace-wakeup.sh [-c CPU] [-o TRACE] [-w N] THREAD PERIOD_US -- COMMAND [ARGS...]
#   -c CPU     the CPU the thread runs on (default 1)
#   -o TRACE   keep the raw trace in this file (default: a temporary file, removed)
#   -w N       worst cycles to show (default 5)
#   THREAD     the thread's name: irb140-loop (the executive's loop), cyclictest
# Needs root (tracefs). Examples:
#   scripts/trace-wakeup.sh irb140-loop 250 -- build/rt/irb140-rt --private-protocol --rate 4000 --cpu 1 --ignore-busload \
#       --bus udp://239.255.40.1:47001 --start --duration 10 -q    # with irb140-plant on that bus
#   scripts/trace-wakeup.sh cyclictest 250 -- cyclictest -m -q -p 80 -a 1 -t1 -i 250 -D 10s
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cpu=1 out="" worst=5
while getopts c:o:w:h opt; do
  case $opt in
    c) cpu=$OPTARG ;;
    o) out=$OPTARG ;;
    w) worst=$OPTARG ;;
    h) sed -n '2,16p' "$0"; exit 0 ;;
    *) sed -n '7,11p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[[ $# -ge 4 && "$3" == "--" ]] || { echo "trace-wakeup: usage: trace-wakeup.sh [options] THREAD PERIOD_US -- COMMAND..." >&2; exit 2; }
thread=$1 period=$2
shift 3
[[ "$cpu" =~ ^[0-9]+$ && "$cpu" -lt 63 ]] || { echo "trace-wakeup: -c: '$cpu' is not a CPU number" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || { echo "trace-wakeup: ftrace needs root" >&2; exit 1; }
tr=/sys/kernel/tracing
if [[ ! -e $tr/trace ]]; then
  mount -t tracefs nodev "$tr" || { echo "trace-wakeup: mount -t tracefs $tr failed" >&2; exit 1; }
fi
events=(sched/sched_switch sched/sched_wakeup timer/hrtimer_start timer/hrtimer_expire_entry
        timer/hrtimer_expire_exit irq/irq_handler_entry irq/softirq_entry irq/softirq_exit)
old_mask=$(cat $tr/tracing_cpumask) old_size=$(cat $tr/buffer_size_kb)
keep=$out
[[ -n "$out" ]] || out=$(mktemp "${TMPDIR:-/tmp}/trace-wakeup.XXXXXX")
restore() {
  echo 0 >$tr/tracing_on
  for e in "${events[@]}"; do echo 0 >"$tr/events/$e/enable" 2>/dev/null || true; done
  echo "$old_mask" >$tr/tracing_cpumask
  echo "$old_size" >$tr/buffer_size_kb
  [[ -n "$keep" ]] || rm -f "$out"
}
trap restore EXIT
echo 0 >$tr/tracing_on
printf '%x\n' $((1 << cpu)) >$tr/tracing_cpumask
echo 30000 >$tr/buffer_size_kb
for e in "${events[@]}"; do
  echo 1 >"$tr/events/$e/enable" || { echo "trace-wakeup: event $e not available" >&2; exit 1; }
done
echo >$tr/trace
echo 1 >$tr/tracing_on
rc=0
"$@" || rc=$?
echo 0 >$tr/tracing_on
cp $tr/trace "$out"
[[ $rc -eq 0 ]] || echo "trace-wakeup: the command exited $rc" >&2
python3 "$here/trace_wakeup.py" "$out" "$thread" "$period" --worst "$worst"
[[ -n "$keep" ]] && echo "raw trace: $out"
exit $rc
