#!/usr/bin/env bash
# scripts/trace_wakeup.py on a hand-made trace whose answer is known: three cycles of a 1 ms
# thread with their timer interrupts 1, 2 and 50 us late and the thread running 2, 3 and 4 us
# after them; a poll timeout off the cycle grid and another thread's timer must be ignored.
set -u
source=$1
py="$source/scripts/trace_wakeup.py"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
L='irb140-loop-42     [001] d..1.'
I='<idle>-0           [001] d.h1.'
S='<idle>-0           [001] d..2.'
sw='sched_switch: prev_comm=swapper/1 prev_pid=0 prev_prio=120 prev_state=R ==> next_comm=irb140-loop next_pid=42 next_prio=19'
cat >"$work/trace" <<TRACE
# tracer: nop
 $L  99.999000: hrtimer_start: hrtimer=000000000000000a function=hrtimer_wakeup expires=5000000500 softexpires=5000000500 mode=ABS was_armed=0
 $I 100.000001: hrtimer_expire_entry: hrtimer=000000000000000a function=hrtimer_wakeup now=5000001500
 $S 100.000003: $sw
 $L 100.000010: hrtimer_start: hrtimer=000000000000000b function=hrtimer_wakeup expires=5000300123 softexpires=5000300123 mode=ABS was_armed=0
 $I 100.000302: hrtimer_expire_entry: hrtimer=000000000000000b function=hrtimer_wakeup now=5000399000
 $S 100.000399: $sw
 $L 100.000400: hrtimer_start: hrtimer=000000000000000c function=hrtimer_wakeup expires=5001000500 softexpires=5001000500 mode=ABS was_armed=0
 cyclictest-7 [001] d..1. 100.000401: hrtimer_start: hrtimer=000000000000000d function=hrtimer_wakeup expires=5001500500 softexpires=5001500500 mode=ABS was_armed=0
 $I 100.001002: hrtimer_expire_entry: hrtimer=000000000000000c function=hrtimer_wakeup now=5001002500
 $S 100.001005: $sw
 $I 100.001501: hrtimer_expire_entry: hrtimer=000000000000000d function=hrtimer_wakeup now=5001500600
 $L 100.001600: hrtimer_start: hrtimer=000000000000000e function=hrtimer_wakeup expires=5002000500 softexpires=5002000500 mode=ABS was_armed=0
 $I 100.002050: hrtimer_expire_entry: hrtimer=000000000000000e function=hrtimer_wakeup now=5002050500
 $S 100.002054: $sw
TRACE
out=$(python3 "$py" "$work/trace" irb140-loop 1000 --worst 1) || { echo "FAIL: trace_wakeup.py failed: $out"; exit 1; }
echo "$out"
fail=0
expect() { grep -Eq "$1" <<<"$out" || { echo "FAIL: no line matching /$1/"; fail=1; }; }
expect '^3 cycles of irb140-loop \(period 1000 us\)'
expect '^interrupt lateness +2\.0 +50\.0 +50\.0 +50\.0$'
expect '^interrupt -> running +3\.0 +4\.0 +4\.0 +4\.0$'
expect '^--- interrupt 50\.0 us late, running 4\.0 us after it, switched in from swapper/1'
# bad input: the file, the thread and the period named
err=$(python3 "$py" "$work/none" irb140-loop 1000 2>&1) && { echo "FAIL: a missing file was accepted"; fail=1; }
grep -q "$work/none: No such file" <<<"$err" || { echo "FAIL: missing-file message: $err"; fail=1; }
err=$(python3 "$py" "$work/trace" nosuch 1000 2>&1) && { echo "FAIL: an absent thread was accepted"; fail=1; }
grep -q "no hrtimer_wakeup timer started by a thread named 'nosuch'" <<<"$err" || { echo "FAIL: absent-thread message: $err"; fail=1; }
err=$(python3 "$py" "$work/trace" irb140-loop 0 2>&1) && { echo "FAIL: period 0 was accepted"; fail=1; }
grep -q "PERIOD_US must be > 0" <<<"$err" || { echo "FAIL: period message: $err"; fail=1; }
[[ $fail == 0 ]] && echo "PASS"
