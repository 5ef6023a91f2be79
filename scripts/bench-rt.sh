#!/usr/bin/env bash
# System benchmarks: the executive against the OS floor (cyclictest), the plant, the simulator,
# the daemons' memory, the bus load and the gain search. Prints Markdown tables (the format of
# docs/performance.md). Needs a Release build (make build) and rt-tests (scripts/deps/bench.txt).
#
# Usage: scripts/bench-rt.sh [-b BUILD] [-d SECONDS] [-k ROUNDS] [-c CPU] [-p PRIORITY] [-r RATES]
#                            [-w US] [-n REPEATS] [--latency-only] [--quick]
#   -b BUILD     build tree (default: build)
#   -d SECONDS   length of each latency run (default 10; the thesis program is 18 s long)
#   -k ROUNDS    interleaved latency rounds per rate (default 1): each round runs cyclictest,
#                the executive, the executive with --wake-early, then cyclictest and the
#                executive together; tables give medians over the rounds with min-max
#   -c CPU       CPU of the loop threads, cyclictest's and the executive's (default 1); the
#                plant (standing in for the drives, other hardware on a real robot) and the
#                executive's other threads run on the other CPUs
#   -p PRIORITY  SCHED_FIFO priority of both (default 80; the plant gets PRIORITY-10)
#   -r RATES     control rates in Hz (default "1000 4000")
#   -w US        --wake-early of the third run of each round (default 20; 0: no such run)
#   -n REPEATS   repeats of the simulator and gain-search timings (default 3)
#   --latency-only  only the executive-vs-cyclictest part
#   --quick      -d 3 -n 1, for a smoke run
# Example (the figures of docs/performance.md): scripts/bench-rt.sh -d 60 -k 3 --latency-only
# Real-time priorities need root or CAP_SYS_NICE; without them the runs go on unprivileged and
# the report says so. Each run uses its own bus port and LCM port on the loopback.
set -uo pipefail

here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
build=build dur=10 cpu=1 prio=80 rates="1000 4000" repeats=3 rounds=1 early=20 latency_only=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    -b) build=$2; shift 2 ;;
    -d) dur=$2; shift 2 ;;
    -c) cpu=$2; shift 2 ;;
    -p) prio=$2; shift 2 ;;
    -r) rates=$2; shift 2 ;;
    -n) repeats=$2; shift 2 ;;
    -k) rounds=$2; shift 2 ;;
    -w) early=$2; shift 2 ;;
    --latency-only) latency_only=1; shift ;;
    --quick) dur=3; repeats=1; shift ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "bench-rt: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ "$build" = /* ]] || build="$top/$build"
plant="$build/plant_ode/irb140-plant" rt="$build/rt/irb140-rt" sim="$build/tools/irb140-sim"
ident="$build/tools/ident/irb140-ident"
model="$top/models/irb140.yaml" drives="$top/models/irb140-drives.yaml"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bench-rt.XXXXXX")
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT INT TERM
port=$((47300 + $$ % 500))
next_port() { port=$((port + 1)); }

have() { [[ -x "$1" ]]; }
ct=$(command -v cyclictest || true)
chrt_ok=0
if chrt -f 1 true 2>/dev/null; then chrt_ok=1; fi

echo "# System benchmarks ($(date +%F))"
echo
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores," \
     "Linux $(uname -r), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "command: scripts/bench-rt.sh -b ${build#$top/} -d $dur -k $rounds -c $cpu -p $prio -r \"$rates\" -w $early -n $repeats$([[ $latency_only = 1 ]] && echo ' --latency-only')"
[[ $chrt_ok = 1 ]] || echo "note: no permission for SCHED_FIFO: latency figures are for normal scheduling"
echo

# ---- helpers ---------------------------------------------------------------------------------
# cyclictest histogram (us, count) -> "min avg p99 p99.9 max overruns" (overrun: latency >= period)
hist_stats() { # file period_us
  awk -v period="$2" '
    BEGIN { n = 0; tot = 0; sum = 0; ovf = 0; mx = 0 }
    /^[0-9]+ [0-9]+$/ { v = $1 + 0; c = $2 + 0; if (c > 0) { val[n] = v; cnt[n] = c; n++; tot += c; sum += v * c } }
    /Histogram Overflows/ { ovf = $4 + 0 }
    /Max Latencies/ { mx = $4 + 0 }
    END {
      if (tot == 0) { print "- - - - - -"; exit }
      c = 0; p99 = -1; p999 = -1; over = 0
      for (i = 0; i < n; i++) {
        c += cnt[i]
        if (p99 < 0 && c >= 0.99 * (tot + ovf)) p99 = val[i]
        if (p999 < 0 && c >= 0.999 * (tot + ovf)) p999 = val[i]
        if (val[i] >= period) over += cnt[i]
      }
      if (p99 < 0) p99 = mx; if (p999 < 0) p999 = mx
      printf "%d %.1f %d %d %d %d\n", val[0], sum / tot, p99, p999, mx, over + ovf
    }' "$1"
}
# a row of irb140-rt's loop statistics -> "count min mean p99 p99.9 max"
rt_row() { # file "row label"
  awk -v lab="$2" 'index($0, lab) == 1 { s = substr($0, length(lab) + 1); print s; exit }' "$1" | awk '{print $1, $2, $3, $4, $5, $6}'
}
rt_overruns() { grep -o 'overruns [0-9]*' "$1" | head -1 | awk '{print $2}'; }
rt_lost() { grep -o 'feedback frames lost [0-9]*' "$1" | head -1 | awk '{print $4}'; }
rt_final() { grep -m1 '^final state' "$1" | sed 's/^final state //'; }
median() { sort -g | awk '{a[NR] = $1} END { if (NR == 0) { print "-"; exit } if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
minmax() { sort -g | awk 'NR == 1 {mn = $1} {mx = $1} END {print mn, mx}'; }
fifo() { if [[ $chrt_ok = 1 ]]; then chrt -f "$1" "${@:2}"; else "${@:2}"; fi; }

run_cyclictest() { # rate out_hist
  local interval=$((1000000 / $1))
  fifo "$prio" "$ct" -m -q -p "$prio" -a "$cpu" -t1 -i "$interval" -D "${dur}s" -h 5000 --histfile="$2" >/dev/null 2>&1
}
# The plant stands in for the drives (other hardware on a real robot): it runs off the loop CPU.
others=$(taskset -pc $$ 2>/dev/null | sed 's/.*: //' | tr ',' '\n' |
         awk -F- -v c="$cpu" '{ hi = ($2 == "" ? $1 : $2); for (i = $1; i <= hi; i++) if (i != c) printf "%s%d", (n++ ? "," : ""), i }')
plant_pin=()
[[ -n "$others" ]] && plant_pin=(taskset -c "$others")
run_executive() { # rate out_file rss_file_plant rss_file_rt [extra irb140-rt options]
  next_port
  local bus="udp://239.255.40.1:$port" lcm="udpm://239.255.76.67:$((7700 + port % 200))?ttl=0"
  # SYNC watchdog: 10 ms whatever the rate (a fixed number of periods would be 2.5 ms at 4 kHz)
  /usr/bin/time -v -o "$3" "${plant_pin[@]}" chrt -f $((prio - 10)) "$plant" --private-protocol --bus "$bus" -m "$model" -d "$drives" \
    --rate "$1" --watchdog $(( $1 / 100 > 10 ? $1 / 100 : 10 )) --duration $((dur + 5)) >"$2.plant" 2>&1 &
  local pp=$!
  pids+=("$pp")
  sleep 0.5
  local prio_args=(--priority "$prio")
  [[ $chrt_ok = 1 ]] || prio_args=(--priority 0)
  # the user-space bus has no bit rate: rates a real CAN FD bus could not carry are allowed here
  /usr/bin/time -v -o "$4" "$rt" --private-protocol --bus "$bus" --rate "$1" --start --duration "$dur" "${prio_args[@]}" \
    --cpu "$cpu" --missing-limit 50 --ignore-busload -q --lcm "$lcm" "${@:5}" >"$2" 2>&1
  # /usr/bin/time ignores SIGINT: signal the plant itself (time's child, then taskset's/chrt's exec)
  local child
  child=$(pgrep -P "$pp" 2>/dev/null | head -1)
  [[ -n "$child" ]] && kill -INT "$child" 2>/dev/null
  wait "$pp" 2>/dev/null
}
rss_kib() { grep -m1 'Maximum resident set size' "$1" 2>/dev/null | awk '{print $NF}'; }

# ---- executive vs cyclictest ------------------------------------------------------------------
# One record per run and round: "min avg p99 p99.9 max overruns" appended to $tmp/S_RATE_RUN_WHO;
# per-round p99.9 ratios to $tmp/R_RATE_RUN; the executive's I/O, compute, losses to $tmp/X_RATE_RUN.
record_ct() { # hist rate run
  hist_stats "$1" $((1000000 / $2)) >>"$tmp/S_$2_$3_cyclictest"
}
record_rt() { # out rate run ct_p999
  local f=$1 e
  e=$(rt_row "$f" "wake-up latency" | awk '{print $2, $3, $4, $5, $6}')
  if [[ -z "$e" ]]; then
    echo "$(head -1 "$f" | sed 's/|/\\|/g')" >"$tmp/F_$2_$3"
    return
  fi
  echo "$e $(rt_overruns "$f")" >>"$tmp/S_$2_$3_executive"
  awk -v a="$(awk '{print $4}' <<<"$e")" -v b="$4" 'BEGIN { if (b > 0) printf "%.2f\n", a / b }' >>"$tmp/R_$2_$3"
  echo "$(rt_row "$f" "I/O (SYNC -> 6 feedback)" | awk '{print $4, $6}') $(rt_row "$f" "compute (update)" | awk '{print $4, $6}')" \
       "$(rt_lost "$f") $(rt_final "$f" | tr ' ' '_')" >>"$tmp/X_$2_$3"
}
col() { awk -v c="$2" '{print $c}' "$1"; }
agg_row() { # rate run who -> table row
  local f="$tmp/S_$1_$2_$3"
  if [[ ! -s "$f" ]]; then
    echo "| $1 Hz | $2 | $3 | did not run: $(cat "$tmp/F_$1_$2" 2>/dev/null) | | | | | | | |"
    return
  fi
  local mn avg p99 p999 lo hi mx over per ratio=""
  mn=$(col "$f" 1 | sort -g | head -1); avg=$(col "$f" 2 | median | awk '{printf "%.1f", $1}')
  p99=$(col "$f" 3 | median | awk '{printf "%g", $1}')
  p999=$(col "$f" 4 | median | awk '{printf "%g", $1}'); read -r lo hi < <(col "$f" 4 | minmax | awk '{printf "%g %g", $1, $2}')
  mx=$(col "$f" 5 | sort -g | tail -1); over=$(col "$f" 6 | awk '{s += $1} END {print s + 0}')
  per=$(col "$f" 4 | awk '{printf "%s%g", (NR > 1 ? ", " : ""), $1}')
  if [[ $3 = executive && -s "$tmp/R_$1_$2" ]]; then
    local rm rlo rhi
    rm=$(median <"$tmp/R_$1_$2" | awk '{printf "%.2f", $1}'); read -r rlo rhi < <(minmax <"$tmp/R_$1_$2")
    ratio="**$rm** ($rlo–$rhi)"
  fi
  echo "| $1 Hz | $2 | $3 | $mn | $avg | $p99 | $p999 ($lo–$hi) | $per | $mx | $over | $ratio |"
}
if [[ -z "$ct" ]]; then
  echo "## Executive vs cyclictest"
  echo
  echo "cyclictest not installed (Debian rt-tests: scripts/setup-deps.sh): skipped"
elif ! have "$plant" || ! have "$rt"; then
  echo "## Executive vs cyclictest"
  echo
  echo "irb140-plant or irb140-rt not built in $build: skipped"
else
  runs="alone"
  [[ "$early" != 0 ]] && runs="$runs early"
  runs="$runs together"
  for rate in $rates; do
    for ((r = 1; r <= rounds; ++r)); do
      run_cyclictest "$rate" "$tmp/ct.hist"
      record_ct "$tmp/ct.hist" "$rate" alone
      c999=$(tail -1 "$tmp/S_${rate}_alone_cyclictest" | awk '{print $4}')
      run_executive "$rate" "$tmp/rt_$rate.txt" "$tmp/rss_plant_$rate" "$tmp/rss_rt_$rate"
      record_rt "$tmp/rt_$rate.txt" "$rate" alone "$c999"
      if [[ "$early" != 0 ]]; then
        # compared with the cyclictest run of the same round
        run_executive "$rate" "$tmp/rte_$rate.txt" /dev/null /dev/null --wake-early "$early"
        record_rt "$tmp/rte_$rate.txt" "$rate" early "$c999"
      fi
      # together, same CPU and priority
      run_cyclictest "$rate" "$tmp/ctt.hist" &
      ctp=$!
      run_executive "$rate" "$tmp/rtt_$rate.txt" /dev/null /dev/null
      wait "$ctp"
      record_ct "$tmp/ctt.hist" "$rate" together
      c999=$(tail -1 "$tmp/S_${rate}_together_cyclictest" | awk '{print $4}')
      record_rt "$tmp/rtt_$rate.txt" "$rate" together "$c999"
    done
  done
  echo "## Executive vs cyclictest (wake-up latency, us; $rounds round(s) of ${dur} s per run, CPU $cpu, SCHED_FIFO $prio)"
  echo
  echo "Each round runs cyclictest alone, the executive alone$([[ "$early" != 0 ]] && echo ", the executive with --wake-early $early (\"early\") alone"), then"
  echo "both together on the same CPU; the ratio of a round is the executive's p99.9 over the cyclictest"
  echo "p99.9 of the same round (\"early\": the round's cyclictest alone). Medians over the rounds (min–max)."
  echo
  echo "| rate | run | who | min | avg | p99 | p99.9 | p99.9 per round | max | overruns | p99.9 ratio exec/cyclictest (goal ≤ 1.2) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for rate in $rates; do
    for run in $runs; do
      [[ $run = early ]] || agg_row "$rate" "$run" cyclictest
      agg_row "$rate" "$run" executive
    done
  done
  echo
  echo "cyclictest: \`cyclictest -m -q -p $prio -a $cpu -t1 -i PERIOD -D ${dur}s -h 5000\` (1 us buckets);"
  echo "executive: \`irb140-rt --bus udp://… --rate R --start --duration $dur --priority $prio --cpu $cpu --missing-limit 50\`"
  echo "against \`${plant_pin[*]:-} chrt -f $((prio - 10)) irb140-plant --bus udp://… --rate R\` (real time). Overruns: cyclictest"
  echo "wake-ups later than one period; the executive's own overrun count."
  echo
  echo "## Executive cycle I/O and compute (us; medians of the rounds' p99, worst max)"
  echo
  echo "| rate | run | I/O SYNC → 6 feedback p99 / max (goal p99 ≤ 100 at 1 kHz) | compute (controller + trajectory) p99 / max | feedback frames lost | final state |"
  echo "|---|---|---|---|---|---|"
  for rate in $rates; do
    for run in $runs; do
      f="$tmp/X_${rate}_$run"
      if [[ -s "$f" ]]; then
        echo "| $rate Hz | $run | $(col "$f" 1 | median) / $(col "$f" 2 | sort -g | tail -1) |" \
             "$(col "$f" 3 | median) / $(col "$f" 4 | sort -g | tail -1) | $(col "$f" 5 | awk '{s += $1} END {print s + 0}') |" \
             "$(col "$f" 6 | sort -u | tr '_' ' ' | paste -sd';') |"
      else
        echo "| $rate Hz | $run | - | - | - | - |"
      fi
    done
  done
  echo
  echo "## Peak RSS of the daemons (KiB, /usr/bin/time -v, the last round's runs alone)"
  echo
  echo "| rate | irb140-plant | irb140-rt |"
  echo "|---|---|---|"
  for rate in $rates; do
    echo "| $rate Hz | $(rss_kib "$tmp/rss_plant_$rate") | $(rss_kib "$tmp/rss_rt_$rate") |"
  done
fi
echo
[[ $latency_only = 1 ]] && exit 0

# ---- plant real-time factor in lockstep -------------------------------------------------------
echo "## ODE plant real-time factor in lockstep (no bus; \`irb140-plant --bench 20 --profile P --rate 1000 [INTEGRATOR]\`)"
echo
if have "$plant"; then
  echo "| profile | integrator | real-time factor, median (min–max) of $repeats | target |"
  echo "|---|---|---|---|"
  for run in "ideal default" "realistic default" "ideal euler" "realistic euler"; do
    read -r prof integ <<<"$run"
    integ_args=()
    [[ $integ = euler ]] && integ_args=(--integrator euler --inner-step 1e-4)
    vals=()
    for ((k = 0; k < repeats; ++k)); do
      out=$("$plant" --bench 20 --profile "$prof" --rate 1000 "${integ_args[@]}" --q0 0,-10,20,0,30,0 \
              -m "$model" -d "$drives" 2>&1)
      v=$(grep -io 'real-time factor[^0-9]*[0-9.]*' <<<"$out" | grep -o '[0-9.]*$' | head -1)
      [[ -n "$v" ]] && vals+=("$v")
    done
    if [[ ${#vals[@]} -gt 0 ]]; then
      med=$(printf '%s\n' "${vals[@]}" | median); read -r mn mx < <(printf '%s\n' "${vals[@]}" | minmax)
      label=$([[ $integ = euler ]] && echo "ODE Euler, 0.1 ms" || echo "default (Richardson)")
      echo "| $prof | $label | $med ($mn–$mx) | $([[ $prof = ideal ]] && echo '≥ 50' || echo '') |"
    else
      echo "| $prof | $integ | (no real-time factor in the output: $(head -c 120 <<<"$out" | tr '\n' ' ')) | |"
    fi
  done
else
  echo "irb140-plant not built: skipped"
fi
echo

# ---- offline simulator and gain search --------------------------------------------------------
echo "## Offline simulator (\`irb140-sim -q\`, thesis trajectory 20 s at 1 kHz, RK4 ×2) and gain search"
echo
if have "$sim"; then
  echo "| run | wall time [s], median (min–max) of $repeats | speed | peak RSS [KiB] |"
  echo "|---|---|---|---|"
  for ctrl in ctc pid; do
    ts=(); rss=""
    for ((k = 0; k < repeats; ++k)); do
      /usr/bin/time -f '%e %M' -o "$tmp/simtime" "$sim" -q -c "$ctrl" >/dev/null 2>&1
      read -r t m <"$tmp/simtime"; ts+=("$t"); rss=$m
    done
    med=$(printf '%s\n' "${ts[@]}" | median); read -r mn mx < <(printf '%s\n' "${ts[@]}" | minmax)
    speed=$(awk -v t="$med" 'BEGIN { if (t > 0) printf "%.0f× real time", 20 / t; else print "< 0.01 s" }')
    echo "| $ctrl, whole program | $med ($mn–$mx) | $speed | $rss |"
  done
  for jobs in 1 2; do
    ts=()
    for ((k = 0; k < repeats; ++k)); do
      /usr/bin/time -f '%e %M' -o "$tmp/srch" "$sim" --search omega --grid 25:300:12 -j "$jobs" >/dev/null 2>&1
      read -r t m <"$tmp/srch"; ts+=("$t")
    done
    med=$(printf '%s\n' "${ts[@]}" | median); read -r mn mx < <(printf '%s\n' "${ts[@]}" | minmax)
    thr=$(awk -v t="$med" 'BEGIN { if (t > 0) printf "%.1f runs/s", 12 / t; else print "-" }')
    echo "| gain search, 12 CTC runs, $jobs process(es) | $med ($mn–$mx) | $thr | |"
  done
else
  echo "irb140-sim not built: skipped"
fi
echo

# ---- identification ---------------------------------------------------------------------------
echo "## Identification, 60 s of 1 kHz data (\`irb140-ident synth\` of excitation.yaml with 6 periods, then \`identify\` ×$repeats)"
echo
if have "$ident"; then
  sed 's/^    periods: 3$/    periods: 6/' "$top/trajectories/excitation.yaml" >"$tmp/excitation60.yaml"
  echo "| profile | end to end [s], median (min–max) of $repeats | time per stage [s] (last run) |"
  echo "|---|---|---|"
  for prof in ideal realistic; do
    dr=(-d "$drives" -p "$prof") ctl=()
    if [[ $prof = realistic ]]; then
      "$ident" prior "${dr[@]}" -o "$tmp/prior.yaml" >/dev/null 2>&1
      ctl=(-m "$tmp/prior.yaml")
    fi
    if ! "$ident" synth -P "$tmp/excitation60.yaml" -o "$tmp/ex_$prof.lcm" "${dr[@]}" "${ctl[@]}" -c ctc --omega 100 \
        >"$tmp/synth.txt" 2>&1; then
      echo "| $prof | synth failed: $(head -1 "$tmp/synth.txt" | sed 's/|/\\|/g') | |"
      continue
    fi
    ts=() stages=""
    for ((k = 0; k < repeats; ++k)); do
      line=$("$ident" identify "$tmp/ex_$prof.lcm" "${dr[@]}" "${ctl[@]}" 2>&1 | grep '^time per stage')
      [[ -n "$line" ]] || continue
      ts+=("$(sed 's/.*total //' <<<"$line")")
      stages=$(sed 's/^time per stage \[s\]: //; s/; total.*//' <<<"$line")
    done
    if [[ ${#ts[@]} -gt 0 ]]; then
      med=$(printf '%s\n' "${ts[@]}" | median); read -r mn mx < <(printf '%s\n' "${ts[@]}" | minmax)
      echo "| $prof | $med ($mn–$mx) | $stages |"
    else
      echo "| $prof | identify printed no timing | |"
    fi
  done
else
  echo "irb140-ident not built (tools/ident needs Ceres): skipped"
fi
echo

# ---- bus load ---------------------------------------------------------------------------------
echo "## Bus load (\`bench-busload\`)"
echo
if have "$build/bench/bench-busload"; then
  echo '```'
  "$build/bench/bench-busload" | tail -n +3
  echo '```'
else
  echo "bench-busload not built: skipped"
fi
