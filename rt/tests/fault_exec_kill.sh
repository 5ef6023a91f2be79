#!/usr/bin/env bash
# The executive killed (SIGKILL) mid-trajectory, real time: every drive loses the master's
# heartbeat (it consumes 0x77F: 0x1016, master_timeout_ms of the bus file) and quick-stops
# (0x6007 = 3), EMCY 0x8130 from all six within that time of the last SYNC, and brakes; in the
# plant's ground truth the brakes stay engaged and the joints stay put. The drives' SYNC timeout
# is set far above it (1 s), so that the heartbeat is what they react to.
# Lockstep: the drives' heartbeat monitor is wall time there (at least 250 ms, docs/plant.md);
# every drive still faults with EMCY 0x8130 and the brakes engage (no period passes without
# SYNC, so the joints stay put by construction: the truth file is not checked).
# Usage: fault_exec_kill.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT [lockstep|realtime]
mode=${5:-realtime}
[[ $mode == realtime ]] && FAULT_RETRY_ON_STALL=1
. "$(dirname "$0")/fault_lib.sh" "$@"
# the drives' consumer time of the master's heartbeat, ms (0x1016.1's low 16 bits)
hb_ms=$(sed -n 's/^ *master_timeout_ms: *\([0-9]*\).*/\1/p' "$bus_file")
[[ -n "$hb_ms" ]] || fail "no master_timeout_ms in $bus_file"
start_listener 60
if [[ $mode == lockstep ]]; then
  start_plant plant --lockstep
  start_rt "$bus" --lockstep --start
else
  start_plant plant --sync-timeout 1000 --truth "$work/truth.txt"
  start_rt "$bus" --start --priority 80 --missing-limit 20
fi
wait_status "ACTIVE running" 20 >/dev/null || fail "the program did not start"
sleep 1
kill -KILL "$rt_pid"; wait "$rt_pid" 2>/dev/null
echo "executive killed while running"
sleep 1.5
stop_listener; listen=$(cat "$work/listen.out")
kill -TERM "$plant_pid"; wait "$plant_pid"; prc=$?
[[ $prc -eq 0 ]] || fail "plant exit status $prc"
echo "$listen"
for n in 1 2 3 4 5 6; do
  line=$(grep "^node $n " <<<"$listen")
  [[ "$line" == *"emcy 0x8130"* ]] || fail "drive $n sent no heartbeat-lost EMCY: $line"
  ms=$(sed -n 's/.*after_last_sync_ms \([0-9.]*\).*/\1/p' <<<"$line")
  [[ $mode == lockstep ]] && continue
  is "$ms" "<=" $((hb_ms + 25)) || fail "drive $n faulted $ms ms after the last SYNC (master heartbeat consumed for $hb_ms ms)"
done
if [[ $mode == lockstep ]]; then
  echo "PASS (lockstep): all six drives faulted on the master's heartbeat loss after the executive was killed"
  exit 0
fi
# ground truth: after the last period with the brakes released every brake stays engaged; the
# arm, moving when the brakes closed, stops within 0.2 s (the brakes' 3·tau_max) and then
# does not move at all
awk '!/^#/ && NF == 38 { n++; t[n] = $1; b[n] = $NF; for (i = 2; i <= 7; i++) q[n, i] = $i; if ($NF == 0) last = n }
  END {
    if (!last || last == n) { print "no release/brake sequence in the truth file"; exit 1 }
    bad = 0; stop = 0; creep = 0; s = last + 200
    for (k = last + 1; k <= n; k++) {
      if (b[k] != 63) bad++
      for (i = 2; i <= 7; i++) {
        d = q[k, i] - q[last + 1, i]; if (d < 0) d = -d; if (k <= s && d > stop) stop = d
        if (k > s) { d = q[k, i] - q[s, i]; if (d < 0) d = -d; if (d > creep) creep = d }
      }
    }
    printf "truth: brakes engaged at t = %.3f s, then %d periods: brakes released in %d; stopping distance %.3g rad, then max |dq| %.3g rad over %.1f s\n", t[last + 1], n - last, bad, stop, creep, (n - s) / 1000
    exit !(bad == 0 && stop < 0.05 && creep < 1e-5 && n - s > 500)
  }' "$work/truth.txt" || fail "the joints moved or a brake opened after the heartbeat loss"
echo "PASS: all six drives faulted on the master's heartbeat loss and braked; the joints stayed put"
