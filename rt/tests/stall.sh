# Sourced by the real-time test runners (system_run.sh, fault_lib.sh): when a failed run may be
# retried once. A shared machine can stop the loop by itself, and the executive's output says
# so: 10 or more cycles skipped, or a wake-up later than a quarter period (the SYNC then comes
# after the plant has integrated the next period: docs/plant.md).
# machine_stalled TEXT : exit 0 when TEXT (the executive's output) shows a stall; prints what
# it saw ("skipped N, latest wake-up W us of a P us period").
machine_stalled() {
  local skipped late rate
  skipped=$(sed -n 's/.*cycles skipped \([0-9]*\).*/\1/p' <<<"$1" | sort -n | tail -1)
  late=$(awk '/wake-up latency/ { for (i = 1; i < NF; i++) if ($i == "latency") print $(i + 6) }' <<<"$1" | sort -g | tail -1)
  rate=$(sed -n 's/.*cycles at \([0-9.]*\) Hz.*/\1/p' <<<"$1" | head -1)
  echo "skipped ${skipped:-?}, latest wake-up ${late:-?} us of a $(awk -v r="${rate:-0}" 'BEGIN { print (r > 0 ? 1e6 / r : "?") }') us period"
  awk -v s="${skipped:-0}" -v w="${late:-0}" -v r="${rate:-0}" 'BEGIN { exit !(s >= 10 || (r > 0 && w >= 0.25e6 / r)) }'
}
