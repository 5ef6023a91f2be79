#!/usr/bin/env python3
"""Split a periodic thread's wake-up latency into its two parts, from an ftrace text trace.

For every cycle timer of the thread (hrtimer_wakeup timers whose expiry lies on the period's
grid), two intervals:
  interrupt lateness  hrtimer_expire_entry's `now` minus the timer's `expires` (the timer
                      interrupt came late: idle exit, a halted vCPU, interrupts masked);
  to running          from that expiry to the sched_switch onto the thread (the scheduler,
                      or a non-preemptible kernel section of whatever else ran on the CPU).
Prints their percentiles and the worst cycles with the events just before them.

Usage: trace_wakeup.py TRACE THREAD_NAME PERIOD_US [--worst N]
Input: the `trace` file of tracefs with the events sched_switch, sched_wakeup, hrtimer_start,
hrtimer_expire_entry (and any others, shown as context). scripts/trace-wakeup.sh records it.
"""
import argparse
import collections
import re
import sys

LINE = re.compile(r'^\s*(?P<comm>.+?)-(?P<pid>\d+)\s+\[(?P<cpu>\d+)\]\s+\S+\s+(?P<t>[\d.]+): (?P<event>\w+): (?P<rest>.*)$')
FIELD = re.compile(r'(\w+)=(\S+)')


def percentile(values, p):
    s = sorted(values)
    return s[min(len(s) - 1, int(p * len(s)))] if s else float('nan')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('trace')
    ap.add_argument('thread', help='the thread\'s name as the trace shows it (comm), e.g. irb140-loop, cyclictest')
    ap.add_argument('period_us', type=float)
    ap.add_argument('--worst', type=int, default=5, help='worst cycles to show (default 5)')
    a = ap.parse_args()
    period = int(round(a.period_us * 1000))
    if period <= 0:
        sys.exit('trace_wakeup: PERIOD_US must be > 0')
    name = a.thread[:15]  # the kernel keeps 15 characters of a name

    events = []
    try:
        with open(a.trace) as f:
            for line in f:
                m = LINE.match(line)
                if m:
                    events.append((m['comm'].strip(), float(m['t']), m['event'], m['rest']))
    except OSError as e:
        sys.exit(f'trace_wakeup: {a.trace}: {e.strerror}')
    if not events:
        sys.exit(f'trace_wakeup: {a.trace}: no ftrace events in it')

    # the cycle grid: the commonest expiry residue of the thread's hrtimer_wakeup timers
    residues = collections.Counter()
    for comm, _, ev, rest in events:
        if ev == 'hrtimer_start' and comm == name and 'function=hrtimer_wakeup' in rest:
            residues[int(dict(FIELD.findall(rest))['expires']) % period] += 1
    if not residues:
        sys.exit(f'trace_wakeup: no hrtimer_wakeup timer started by a thread named {name!r} in the trace')
    grid = residues.most_common(1)[0][0]

    expires = {}
    pending = None
    context = collections.deque(maxlen=8)
    cycles = []  # (interrupt lateness us, to running us, context, what ran before)
    for comm, t, ev, rest in events:
        if ev == 'hrtimer_start' and comm == name and 'function=hrtimer_wakeup' in rest:
            d = dict(FIELD.findall(rest))
            expires[d['hrtimer']] = int(d['expires'])
        elif ev == 'hrtimer_expire_entry' and 'function=hrtimer_wakeup' in rest:
            d = dict(FIELD.findall(rest))
            e = expires.pop(d['hrtimer'], None)
            if e is not None and e % period == grid:
                pending = (t, (int(d['now']) - e) / 1e3, list(context))
        elif ev == 'sched_switch' and pending and f'next_comm={name} ' in rest + ' ':
            t0, late, ctx = pending
            prev = dict(FIELD.findall(rest)).get('prev_comm', '?')
            cycles.append((late, (t - t0) * 1e6, ctx, prev))
            pending = None
        context.append(f'{t:.6f} {comm:>16} {ev}: {rest[:90]}')
    if not cycles:
        sys.exit(f'trace_wakeup: no cycle of {name!r} found (is the period {a.period_us} us right?)')

    print(f'{len(cycles)} cycles of {name} (period {a.period_us:g} us), latency parts in us:')
    print(f'{"part":<22}{"p50":>8}{"p99":>8}{"p99.9":>8}{"max":>9}')
    for label, k in (('interrupt lateness', 0), ('interrupt -> running', 1)):
        v = [c[k] for c in cycles]
        print(f'{label:<22}{percentile(v, .5):8.1f}{percentile(v, .99):8.1f}{percentile(v, .999):8.1f}{max(v):9.1f}')
    v = [c[0] + c[1] for c in cycles]
    print(f'{"sum":<22}{percentile(v, .5):8.1f}{percentile(v, .99):8.1f}{percentile(v, .999):8.1f}{max(v):9.1f}')
    ranked = sorted(cycles, key=lambda c: -(c[0] + c[1]))
    worst, tail = ranked[:a.worst], ranked[:max(1, len(cycles) // 1000)]
    idle = sum(1 for c in tail if c[3].startswith('swapper'))
    late = sum(1 for c in tail if c[0] >= c[1])
    print(f'worst 0.1 % ({len(tail)} cycles): interrupt lateness the larger part in {late}, '
          f'CPU idle before in {idle}')
    for late_us, run_us, ctx, prev in worst:
        print(f'--- interrupt {late_us:.1f} us late, running {run_us:.1f} us after it, switched in from {prev}')
        for c in ctx[-5:]:
            print('    ' + c)


if __name__ == '__main__':
    main()
