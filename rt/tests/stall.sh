# Sourced by the real-time test runners (system_run.sh, fault_lib.sh). A shared machine can stop
# a real-time run by itself: the loop thread or the plant not run for milliseconds. The
# executive's output says so (cycles skipped, the wake-up maximum), and so does the
# plant's ("irb140-plant: stalled"). Policy: a failed run that shows a stall is inconclusive and
# is run again, up to 3 runs in all; when the last fails with a stall too, the verdict is
# INCONCLUSIVE (exit 77, ctest "Skipped"), never a pass and never a fail. A run that fails
# without a stall fails. (Measured on a shared 2-core VM: 2 in 11 real-time runs of 18 s met a
# 26-36 ms stall.) Lockstep runs have no stall (their deadline is a guard: "lockstep timeouts").
# machine_stalled TEXT : exit 0 when TEXT (the executive's and plant's output) shows a stall;
# prints what it saw.
machine_stalled() {
  local skipped late rate plant lockstep
  skipped=$(sed -n 's/.*cycles skipped \([0-9]*\).*/\1/p' <<<"$1" | sort -n | tail -1)
  late=$(awk '/wake-up latency/ { for (i = 1; i < NF; i++) if ($i == "latency") print $(i + 6) }' <<<"$1" | sort -g | tail -1)
  rate=$(sed -n 's/.*cycles at \([0-9.]*\) Hz.*/\1/p' <<<"$1" | head -1)
  plant=$(sed -n 's/^irb140-plant: stalled \([0-9.]*\) ms.*/\1/p' <<<"$1" | sort -g | tail -1)
  lockstep=$(sed -n 's/.*lockstep timeouts \([0-9]*\).*/\1/p' <<<"$1" | sort -n | tail -1)
  echo "loop: skipped ${skipped:-?}, latest wake-up ${late:-?} us of a $(awk -v r="${rate:-0}" 'BEGIN { print (r > 0 ? 1e6 / r : "?") }') us period; plant: longest stall ${plant:-0} ms; lockstep timeouts ${lockstep:-0}"
  # a stall: a skipped cycle, a wake-up 3/4 of a period late (the plant has then integrated the
  # next period, docs/plant.md), a plant not run for a period, a lockstep guard reached. Shorter
  # hiccups are the real-time runs' noise, inside their bounds: they never excuse a failure.
  awk -v s="${skipped:-0}" -v w="${late:-0}" -v r="${rate:-0}" -v p="${plant:-0}" -v l="${lockstep:-0}" \
    'BEGIN { exit !(s >= 1 || (r > 0 && w >= 0.75e6 / r) || (r > 0 && p >= 1e3 / r) || l > 0) }'
}
# with_stall_policy RUN... : run RUN (a command or function that prints the run's output and
# returns its status) under the policy above.
with_stall_policy() {
  local out rc seen attempt
  for attempt in 1 2 3; do
    out=$("$@" 2>&1); rc=$?
    if [[ $rc -eq 0 || $rc -eq 77 ]] || ! seen=$(machine_stalled "$out"); then
      echo "$out"
      return $rc
    fi
    # a stalled run's verdict does not count: its FAIL lines are shown as what they are
    sed 's/^FAIL:/failed in a stalled run:/' <<<"$out"
    [[ $attempt -lt 3 ]] && echo "NOTE: inconclusive, the machine stalled run $attempt ($seen): once more"
  done
  echo "INCONCLUSIVE: the machine stalled all 3 runs ($seen); nothing was shown, either way"
  return 77
}
