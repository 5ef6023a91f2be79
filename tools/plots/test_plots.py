#!/usr/bin/env python3
"""ctest: irb140-plots renders the figures of short runs with the right axes and points,
compares two logs on the same axes and exports CSV with the documented columns.

The expected numbers of points come from reading the logs independently here (lcm's
EventLog), not from the tool. Usage: test_plots.py IRB140_PLOTS TYPES_DIR WORK_DIR MODEL
"""
import csv
import json
import os
import shutil
import subprocess
import sys

import lcm
import matplotlib.image

plots, types_dir, work, model = sys.argv[1:5]
sys.path.insert(0, types_dir)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def channel_counts(path):
    counts = {}
    for ev in lcm.EventLog(path, "r"):
        counts[ev.channel] = counts.get(ev.channel, 0) + 1
    return counts


def run(args):
    p = subprocess.run([plots] + args, capture_output=True, text=True, timeout=240)
    if p.returncode:
        print(p.stdout, p.stderr)
        sys.exit(f"irb140-plots {' '.join(args)}: exit {p.returncode}")
    return p


def figure_axes(man, name):
    return {a["title"]: a for a in man["figures"][name]["axes"]}


ctc, pid = os.path.join(work, "ctc.lcm"), os.path.join(work, "pid.lcm")
n = channel_counts(ctc)
n_ctrl, n_joint, n_tcp = n["IRB140_CONTROLLER_STATE"], n["IRB140_JOINT_STATE"], n["IRB140_TCP_POSE"]
check(n_tcp >= 18000, f"only {n_tcp} TCP poses in the log")

# ---- one log: four figures ----
out = os.path.join(work, "one")
shutil.rmtree(out, ignore_errors=True)
p = run([ctc, "-o", out, "--model", model, "--csv", "IRB140_JOINT_STATE", "--csv", "IRB140_EXEC_STATUS"])
check("reading ctc.lcm: 100 %" in p.stderr, "no progress line")
man = json.load(open(os.path.join(out, "manifest.json")))
for name, (w, h) in {"torque": (1320, 990), "pose_error": (1320, 1100), "circles": (1430, 660), "power": (1320, 550)}.items():
    f = os.path.join(out, name + ".png")
    check(os.path.isfile(f), f"{name}.png missing")
    if os.path.isfile(f):
        img = matplotlib.image.imread(f)
        check(img.shape[1] == w and img.shape[0] == h, f"{name}.png is {img.shape[1]}x{img.shape[0]}, not {w}x{h}")
        check(img.std() > 0.01, f"{name}.png is blank")

ax = figure_axes(man, "torque")
check(len(ax) == 6, f"torque: {len(ax)} axes")
tau_max = [150, 150, 150, 8.58, 8.58, 4.91]
for j in range(6):
    a = ax.get(f"joint {j + 1}")
    check(a is not None, f"torque: no axes for joint {j + 1}")
    if a:
        pts = [l["points"] for l in a["lines"]]
        check(pts == [n_ctrl, 2, 2], f"torque joint {j + 1}: points {pts}, expected [{n_ctrl}, 2, 2]")
        check(a["ylabel"] == "tau* [N*m]", "torque ylabel")

ax = figure_axes(man, "pose_error")
names = ["x", "y", "z", "quaternion a", "quaternion b", "quaternion c", "quaternion d"]
check(sorted(ax) == sorted(names), f"pose_error axes {sorted(ax)}")
for k in names:
    if k in ax:
        pts = [l["points"] for l in ax[k]["lines"]]
        check(pts == [n_tcp], f"pose_error {k}: points {pts}, expected [{n_tcp}]")

ax = list(man["figures"]["circles"]["axes"])
check(len(ax) == 2, f"circles: {len(ax)} axes")
if len(ax) == 2:
    pts = [l["points"] for l in ax[0]["lines"]]
    check(pts[:2] == [n_tcp, n_tcp], f"circles plan view: points {pts}")
    check(ax[1]["title"].startswith("close-up"), "circles: no close-up")
    check(all(2 <= l["points"] <= 7 for l in ax[1]["lines"]), "circles close-up points")

ax = list(man["figures"]["power"]["axes"])
check(len(ax) == 1, f"power: {len(ax)} axes")
if ax:
    pts = [l["points"] for l in ax[0]["lines"]]
    # Controller and joint state of the same cycle: every cycle has both.
    check(pts == [min(n_ctrl, n_joint)] * 7, f"power: points {pts}")
    check([l["label"] for l in ax[0]["lines"]][-1] == "total", "power: no total")

# ---- CSV ----
cols = open(os.path.join(out, "IRB140_JOINT_STATE.csv")).readline().strip().split(",")
expected = (["log_utime", "channel", "utime", "cycle"]
            + [f"{f}_{i}" for f in ("q", "qd", "current", "torque", "statusword", "fresh") for i in range(1, 7)])
check(cols == expected, f"joint state CSV columns {cols}")
rows = list(csv.reader(open(os.path.join(out, "IRB140_JOINT_STATE.csv"))))[1:]
check(len(rows) == n_joint, f"joint state CSV: {len(rows)} rows, log has {n_joint}")
check(all(r[1] == "IRB140_JOINT_STATE" for r in rows), "joint state CSV channel column")
check(all(r[-1] in ("0", "1") for r in rows), "fresh_6 not 0/1")
check(int(rows[-1][3]) > int(rows[0][3]), "cycles not increasing")
rows = list(csv.DictReader(open(os.path.join(out, "IRB140_EXEC_STATUS.csv"))))
check(len(rows) == n["IRB140_EXEC_STATUS"], "exec status CSV rows")
check({"state_name", "fault_reason", "program", "move_index"} <= set(rows[0]), "exec status CSV columns")
check(rows[-1]["state_name"] == "INACTIVE", "exec status CSV last state")
cols = subprocess.run([plots, "--columns", "loop_stats_t"], capture_output=True, text=True).stdout.strip().split(",")
check("wakeup.p999" in cols and cols[-1] == "wakeup_histogram", f"loop_stats_t columns {cols}")

# ---- two logs on the same axes ----
out2 = os.path.join(work, "compare")
shutil.rmtree(out2, ignore_errors=True)
run([ctc, pid, "-o", out2, "-l", "CTC", "-l", "PID", "-q", "--csv", "all", "--figures", "torque,pose_error,power"])
man = json.load(open(os.path.join(out2, "manifest.json")))
check(sorted(man["figures"]) == ["pose_error", "power", "torque"], f"figures {sorted(man['figures'])}")
m = channel_counts(pid)
a = figure_axes(man, "torque")["joint 2"]
check([l["label"] for l in a["lines"]][:2] == ["CTC", "PID"], f"compare labels {[l['label'] for l in a['lines']]}")
check([l["points"] for l in a["lines"]][:2] == [n_ctrl, m["IRB140_CONTROLLER_STATE"]], "compare points")
a = figure_axes(man, "power")
lines = list(a.values())[0]["lines"]
check([l["label"] for l in lines] == ["total CTC", "total PID"], f"compare power lines {[l['label'] for l in lines]}")
for label, counts in (("CTC", n), ("PID", m)):
    for ch, c in counts.items():
        f = os.path.join(out2, f"{label}-{ch}.csv")
        if not os.path.isfile(f):
            failures.append(f"{label}-{ch}.csv missing")
            continue
        rows = sum(1 for _ in open(f)) - 1
        check(rows == c, f"{label}-{ch}.csv: {rows} rows, log has {c}")
check(not os.path.exists(os.path.join(out2, "circles.png")), "--figures not honoured")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("irb140-plots: figures, manifest, comparison and CSV as expected")
