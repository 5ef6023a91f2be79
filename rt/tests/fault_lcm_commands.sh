#!/usr/bin/env bash
# Hostile commands on IRB140_COMMAND against a live executive (lockstep, or real time at 500 Hz): wrong type
# hash, truncated, over-long, empty and garbage messages, unknown kinds, a program file, NaN/Inf
# and out-of-range gains, an unknown controller, commands illegal in the lifecycle state: each
# rejected with its precise reason while the state stays INACTIVE and the plant's brakes stay
# engaged; then, ACTIVE, a flood of 500 commands in 0.5 s: at most the burst plus the refill is accepted,
# the rest is refused by the rate limit, the loop keeps its rate and nothing faults. The rate
# limit is per second of wall time: the flood runs in real time only.
# Usage: fault_lcm_commands.sh BUILD SOURCE BUS_PORT_A,B,C LCM_PORT lockstep|realtime
mode=${5:-realtime}
[[ $mode == realtime ]] && FAULT_RETRY_ON_STALL=1
. "$(dirname "$0")/fault_lib.sh" "$@"
if [[ $mode == lockstep ]]; then
  # an idle executive in lockstep cycles at some 10 kHz: one telemetry record in 100 (and every
  # state change) keeps the LCM group from flooding irb140-cmd's socket
  start_plant plant --lockstep --truth "$work/truth.txt"
  start_rt "$bus" --lockstep --telemetry-every 100
else
  start_plant plant --rate 500 --sync-timeout 1000 --truth "$work/truth.txt"
  start_rt "$bus" --priority 80 --missing-limit 50 --rate 500
fi
wait_status "state INACTIVE" 10 >/dev/null || fail "the executive did not come up"
enc() { "$tests_bin/fault_lcm" encode "$@"; }
n_rejected=0
expect_rejected() {  # expect_rejected "reason substring" irb140-cmd-args...
  local want=$1; shift
  out=$(cmd "$@"); rc=$?
  [[ $rc -eq 1 ]] || fail "'$(printf '%.50s' "$*")' should be rejected (exit $rc): $out"
  [[ "$out" == *"$want"* ]] || fail "'$(printf '%.50s' "$*")' rejected for another reason: $out (wanted: $want)"
  st=$(cmd status); [[ "$st" == "state INACTIVE" ]] || fail "state changed to $st"
  n_rejected=$((n_rejected + 1))
  printf '%-40.40s -> %s\n' "$*" "$out"
}
valid=$(enc 4 1 0)                                  # SWITCH_CONTROLLER ctc: a valid message
bad_hash=$(printf '%02x' $(( (0x${valid:0:2} + 1) % 256 )))${valid:2}
expect_rejected "wrong type hash or truncated" --raw "$bad_hash"
expect_rejected "wrong type hash or truncated" --raw "${valid:0:40}"
expect_rejected "wrong type hash or truncated" --raw "${valid:0:$(( ${#valid} - 2 ))}"
expect_rejected "of which only" --raw "${valid}$(printf '00%.0s' $(seq 64))"
expect_rejected "wrong type hash or truncated" --raw ""
expect_rejected "wrong type hash or truncated" --raw "$(head -c 2000 /dev/urandom | od -An -tx1 -v | tr -d ' \n')"
expect_rejected "unknown command kind 42" --raw "$(enc 42 0 0)"
expect_rejected "unknown command kind -1" --raw "$(enc -1 0 0)"
expect_rejected "programs are fixed at start" --raw "$(enc 3 0 0 /etc/passwd)"
expect_rejected "omega[0] = nan is not in [0.001, 2000]" omega nan
expect_rejected "omega[0] = inf is not in [0.001, 2000]" omega inf
expect_rejected "omega[0] = -inf is not in [0.001, 2000]" omega -inf
expect_rejected "omega[0] = 0 is not in [0.001, 2000]" omega 0
expect_rejected "omega[0] = 1e+09 is not in [0.001, 2000]" omega 1e9
expect_rejected "kp[0] = nan is not in [1e-6, 1e7]" --raw "$(enc 5 2 nan)"
expect_rejected "kp[0] = inf is not in [1e-6, 1e7]" --raw "$(enc 5 3 inf)"
expect_rejected "kp[0] = -1 is not in [1e-6, 1e7]" --raw "$(enc 5 2 -1)"
expect_rejected "controller 7 is not 1 (CTC), 2 (PID) or 3 (PD+G)" --raw "$(enc 5 7 10)"
expect_rejected "controller 0 is not" --raw "$(enc 4 0 0)"
expect_rejected "activate first" start
expect_rejected "" deactivate
expect_rejected "" reset
expect_rejected "not active" move-to-start
# nothing moved: every row of the plant's ground truth so far has every brake engaged, q constant
awk '!/^#/ && NF == 38 { n++; if ($NF != 63) bad++; for (i = 2; i <= 7; i++) { if (n == 1) q[i] = $i; d = $i - q[i]; if (d < 0) d = -d; if (d > m) m = d } }
     END { printf "plant while hostile commands came: %d periods, brakes released in %d, max |dq| %.3g rad\n", n, bad, m; exit !(n > 0 && bad == 0 && m < 1e-6) }' \
  "$work/truth.txt" || fail "the arm moved or a brake opened"

out=$(cmd --wait-drives --wait-state ACTIVE activate) || fail "activate refused: $out"
acc=0 rl=0
if [[ $mode == realtime ]]; then
sleep 1.2   # the token bucket refills
flood=$("$tests_bin/fault_lcm" flood "$lcm" 500 1000) || fail "flood sender failed"
echo "$flood"
read -r acc rl t_sent < <(sed -n 's/.* in \([0-9.]*\) s: accepted \([0-9]*\) rate_limited \([0-9]*\).*/\2 \3 \1/p' <<<"$flood")
is "$acc" "<=" "$(awk -v t="$t_sent" 'BEGIN { print int(20 + 50 * (t + 0.1) + 1) }')" || fail "$acc accepted: the rate limit let too many through"
is "$acc" ">=" 15 || fail "only $acc accepted of a fresh burst of 20"
is "$rl" ">=" 400 || fail "only $rl refused by the rate limit"
sleep 1.2
fi
out=$(cmd switch ctc) || fail "a command after the flood was refused: $out"
st=$(cmd status); [[ "$st" == "state ACTIVE" ]] || fail "after the flood: $st"
out=$(cmd shutdown) || fail "shutdown refused: $out"
wait_exit "$rt_pid" 10 || fail "the executive did not exit"
[[ $exit_rc -eq 0 ]] || fail "executive exit status $exit_rc"
sed -n '/^overruns/p; /^final state/p' "$work/rt.log"
run_check_log >/dev/null || fail "the LCM log is not readable to its end"
[[ "$(logval states)" == "INACTIVE>ACTIVE>INACTIVE" ]] || fail "lifecycle: $(logval states)"
mwr=$(logval min_window_rate)
[[ $mode == lockstep ]] || is "$mwr" ">=" 450 || fail "the loop slowed to $mwr Hz"
rej=$(logval last_status | awk '{ print $5 }')
is "$rej" ">=" $((n_rejected + rl)) || fail "rejected count $rej < $n_rejected + $rl"
echo "PASS ($mode): $n_rejected hostile commands rejected with their reasons, nothing moved; flood: $acc accepted, $rl rate-limited, slowest window $mwr Hz"
