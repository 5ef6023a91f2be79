#!/usr/bin/env python3
"""ctest: irb140-top --json against a live short run (plant + executive in lockstep).

Starts irb140-top in JSON snapshot mode, runs the thesis program once, stops the monitor
with SIGTERM (which prints a last snapshot) and checks the snapshots' fields.
Usage: test_top_live.py TOP SHORT_RUN BUILD_DIR MODELS_DIR BUS_PORT LCM_PORT
"""
import json
import signal
import subprocess
import sys
import tempfile
import time

top, short_run, build, models, bus_port, lcm_port = sys.argv[1:7]
url = f"udpm://239.255.76.67:{lcm_port}?ttl=0"
# Snapshots go to a file: a pipe nobody reads would fill and block the monitor.
snap_file = tempfile.TemporaryFile(mode="w+")
mon = subprocess.Popen([top, "--lcm", url, "--json", "--interval", "0.1"], stdout=snap_file, text=True)
time.sleep(0.3)
# Every 10th cycle on the state channels: in lockstep the run goes ~12x faster than real time
# on two cores busy with the plant and the executive, where a monitor would drop messages.
subprocess.run(["nice", "-n", "5", short_run, build, models, bus_port, lcm_port, "--", "--telemetry-every", "10"], check=True, timeout=120)
time.sleep(0.3)
mon.send_signal(signal.SIGTERM)
mon.wait(timeout=10)
snap_file.seek(0)
out = snap_file.read()
assert mon.returncode == 0, f"irb140-top exited {mon.returncode}"
snaps = [json.loads(line) for line in out.splitlines() if line.strip()]
assert len(snaps) >= 3, f"only {len(snaps)} snapshots"
last = snaps[-1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


channels = {c["name"]: c for c in last["channels"]}
expected = {
    "IRB140_JOINT_STATE": "joint_state_t",
    "IRB140_CONTROLLER_STATE": "controller_state_t",
    "IRB140_TCP_POSE": "tcp_pose_t",
    "IRB140_EXEC_STATUS": "exec_status_t",
    "IRB140_LOOP_STATS": "loop_stats_t",
    "IRB140_DRIVE_STATUS": "drive_status_t",
    "IRB140_COMMAND_REPLY": "command_reply_t",
}
for name, typ in expected.items():
    c = channels.get(name)
    check(c is not None, f"channel {name} missing")
    if c:
        check(c["type"] == typ, f"{name}: type {c['type']} != {typ}")
        check(c["count"] > 0, f"{name}: count 0")
        check(c["decode_errors"] == 0, f"{name}: {c['decode_errors']} decode errors")
        check(c["age_s"] >= 0, f"{name}: negative age")
        check(c["bytes"] > 0, f"{name}: no bytes")
# The whole program is 18 s at 1000 Hz: one joint state every 10th cycle, 1821 in all. A
# monitor on a machine busy with other tests may miss some (UDP multicast drops when late).
n_joint = channels.get("IRB140_JOINT_STATE", {}).get("count", 0)
check(500 <= n_joint <= 1830, f"{n_joint} joint states, expected 500..1830")
# While the run was on, some snapshot saw the joint state channel at a high rate.
peak = max((c["rate_hz"] for s in snaps for c in s["channels"] if c["name"] == "IRB140_JOINT_STATE"), default=0)
check(peak > 100, f"peak joint state rate {peak} Hz")

ex = last["exec"]
check(ex is not None, "no exec status")
if ex:
    check(ex["state_name"] == "INACTIVE", f"final state {ex['state_name']}")
    check(ex["fault_reason"] == "", f"fault reason {ex['fault_reason']!r}")
    check(ex["controller"] == "CTC", f"controller {ex['controller']}")
    check(ex["program"] == "thesis test trajectory", f"program {ex['program']!r}")
    check(ex["move_count"] == 9, f"move count {ex['move_count']}")
    check(ex["cycles"] >= 18000, f"cycles {ex['cycles']}")
    check(ex["overruns"] == 0, f"overruns {ex['overruns']}")
    check(ex["commands_rejected"] == 0, "commands rejected")
running = [s["exec"] for s in snaps if s["exec"] and s["exec"]["running"]]
check(len(running) > 0, "no snapshot with the program running")
check(any(e["move_index"] >= 0 and e["state_name"] == "ACTIVE" for e in running), "no ACTIVE move seen")

joints = last["joints"]
check(len(joints) == 6, f"{len(joints)} joints")
for j in joints:
    for k in ("q", "qd", "torque", "q_des", "error", "tau_cmd", "q_min", "q_max", "tau_max"):
        check(isinstance(j.get(k), float) or isinstance(j.get(k), int), f"joint {j['joint']}: {k} = {j.get(k)!r}")
    check(j["q_min"] < j["q_max"] and j["tau_max"] > 0, f"joint {j['joint']}: limits")
    check(abs(j["q"]) < 1e-2, f"joint {j['joint']}: q {j['q']} not back home")
    check(not j["saturated"], f"joint {j['joint']} saturated")
    check(not j["near_lower_limit"] and not j["near_upper_limit"], f"joint {j['joint']} near a limit at home")
# While the program ran, joint 2 carried the arm against gravity.
tau2 = [abs(s["joints"][1]["tau_cmd"]) for s in snaps if s["exec"] and s["exec"]["running"] and s["joints"][1]["tau_cmd"] is not None]
check(tau2 and max(tau2) > 10.0, f"joint 2 torque while running: {max(tau2, default=0)}")

tcp = last["tcp"]
check(tcp is not None, "no TCP pose")
if tcp:
    check(0 < tcp["max_position_error"] < 1e-3, f"max TCP error {tcp['max_position_error']}")
    check(len(tcp["desired"]) == 7 and len(tcp["actual"]) == 7, "pose vectors")

loop = last["loop"]["since_start"]
check(loop is not None, "no since-start loop stats")
if loop:
    check(loop["rate_hz"] == 1000, f"rate {loop['rate_hz']}")
    check(loop["compute"]["count"] >= 18000, "compute count")
    check(0 <= loop["compute"]["min"] <= loop["compute"]["mean"] <= loop["compute"]["max"], "compute min/mean/max order")
drives = last["drives"]
check(len(drives) == 6, f"{len(drives)} drives")
check(last["last_reply"] is not None and last["last_reply"]["accepted"], "last reply")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    print(json.dumps(last)[:3000])
    sys.exit(1)
print(f"irb140-top: {len(snaps)} snapshots, {len(channels)} channels, all fields as expected")
