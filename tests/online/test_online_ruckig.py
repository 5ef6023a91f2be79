#!/usr/bin/env python3
"""The library's online jerk-limited moves (irb140_online_move_plan) against ruckig.

Random start states (moving starts: velocity and acceleration within the limits, and a
velocity that need not pass v_max) and random targets at rest, for one joint and for six
joints synchronised. For every case:
  - the duration is within 1 % of ruckig's (Berscheid & Kröger's reference implementation,
    PyPI `ruckig`, time synchronisation as in the library);
  - every sample is within the limits: |v|, |a| from the library, and velocity, acceleration
    and jerk by finite differences of the sampled positions (a finite difference of a profile
    is a positive-weight average of the derivative, so it must stay within the bound);
  - the sampled velocity is the derivative of the sampled position (trapezoid rule);
  - the start state is the one given and the end state is the target at rest.
Bad input (NaN, limits <= 0, a start outside the limits) must be refused.

Usage: test_online_ruckig.py --dump irb140-online-dump [--workdir DIR] [--cases N]
"""
import argparse
import os
import sys

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory

DT = 0.002  # s, sample step of the library's profile
TOL_T = 0.01  # relative, duration against ruckig
TOL_LIM = 1e-6  # relative slack on the limits (rounding of the finite differences)


def random_limits(rng, n):
    """Limits of the order of an IRB 140's axes (rad/s, rad/s², rad/s³)."""
    return (rng.uniform(1.0, 7.0, n), rng.uniform(4.0, 40.0, n), rng.uniform(20.0, 800.0, n))


def random_state(rng, vmax, amax, jmax, moving):
    """A start velocity/acceleration that the limits admit (v need not pass v_max)."""
    if not moving:
        return 0.0, 0.0
    while True:
        v = rng.uniform(-vmax, vmax)
        a = rng.uniform(-amax, amax)
        if abs(v + a * abs(a) / (2.0 * jmax)) <= vmax:
            return v, a


def make_cases(seed, count):
    rng = np.random.default_rng(seed)
    cases = []
    for k in range(count):
        n = 1 if k % 2 == 0 else 6
        vmax, amax, jmax = random_limits(rng, n)
        moving = k % 4 != 1  # a quarter of the six-joint cases start at rest
        rows = []
        for i in range(n):
            v0, a0 = random_state(rng, vmax[i], amax[i], jmax[i], moving)
            p0 = rng.uniform(-3.0, 3.0)
            # targets near and far: short moves exercise the profiles without cruise
            pf = p0 + rng.choice([-1.0, 1.0]) * rng.choice([rng.uniform(0, 0.05), rng.uniform(0, 4.0)])
            rows.append((p0, v0, a0, pf, vmax[i], amax[i], jmax[i]))
        cases.append(np.array(rows))
    return cases


def ruckig_duration(rows):
    n = len(rows)
    otg = Ruckig(n)
    inp = InputParameter(n)
    inp.current_position = list(rows[:, 0])
    inp.current_velocity = list(rows[:, 1])
    inp.current_acceleration = list(rows[:, 2])
    inp.target_position = list(rows[:, 3])
    inp.target_velocity = [0.0] * n
    inp.target_acceleration = [0.0] * n
    inp.max_velocity = list(rows[:, 4])
    inp.max_acceleration = list(rows[:, 5])
    inp.max_jerk = list(rows[:, 6])
    traj = Trajectory(n)
    res = otg.calculate(inp, traj)
    if res != Result.Working:
        raise RuntimeError(f"ruckig refused {rows.tolist()}: {res}")
    return traj.duration


def run_dump(dump, workdir, cases, name):
    cpath = os.path.join(workdir, f"{name}.txt")
    opath = os.path.join(workdir, f"{name}.bin")
    with open(cpath, "w") as f:
        for rows in cases:
            f.write(f"{len(rows)} {DT!r}\n")
            for r in rows:
                f.write(" ".join(repr(float(x)) for x in r) + "\n")
    rc = os.spawnv(os.P_WAIT, dump, [dump, cpath, opath])
    if rc != 0:
        raise RuntimeError(f"{dump} exited with {rc}")
    data = np.fromfile(opath, dtype="<f8")
    out, at = [], 0
    for rows in cases:
        n = len(rows)
        rc, T = data[at], data[at + 1]
        tmin = data[at + 2 : at + 2 + n]
        at += 2 + n
        if rc != 0:
            out.append((int(rc), 0.0, tmin, None))
            continue
        ns = int(np.floor(T / DT)) + 2
        s = data[at : at + ns * 3 * n].reshape(ns, n, 3)
        at += ns * 3 * n
        out.append((0, T, tmin, s))
    if at != len(data):
        raise RuntimeError(f"dump output has {len(data) - at} values left over")
    return out


def check_samples(rows, T, s):
    """Problems of one sampled move (empty list: none)."""
    bad = []
    p, v, a = s[:, :, 0], s[:, :, 1], s[:, :, 2]
    vmax, amax, jmax = rows[:, 4], rows[:, 5], rows[:, 6]
    lim = 1.0 + TOL_LIM
    if np.any(np.abs(v) > vmax * lim):
        bad.append(f"|v| {np.max(np.abs(v) / vmax):.6f} of v_max")
    if np.any(np.abs(a) > amax * lim):
        bad.append(f"|a| {np.max(np.abs(a) / amax):.6f} of a_max")
    fd_v = np.diff(p, axis=0) / DT
    fd_a = np.diff(p, n=2, axis=0) / DT**2
    fd_j = np.diff(p, n=3, axis=0) / DT**3
    fd_ja = np.diff(a, axis=0) / DT
    for name, x, m, slack in (("Δp/dt", fd_v, vmax, 0), ("Δ²p/dt²", fd_a, amax, 1e-6),
                              ("Δ³p/dt³", fd_j, jmax, 1e-3), ("Δa/dt", fd_ja, jmax, 1e-9)):
        if np.any(np.abs(x) > m * lim + slack):
            bad.append(f"{name} {np.max(np.abs(x) / m):.6f} of its limit")
    trap = (v[1:] + v[:-1]) / 2.0
    # the trapezoid rule's error is dt²/12·|ȧ| <= dt²·j_max/12 (plus the kink at T)
    if np.any(np.abs(fd_v - trap) > DT**2 * jmax / 12.0 * 1.01 + 1e-9):
        bad.append(f"v is not dp/dt: {np.max(np.abs(fd_v - trap)):.3g}")
    start = np.stack([rows[:, 0], rows[:, 1], rows[:, 2]], axis=1)
    if np.any(np.abs(s[0] - start) > 1e-12 * (1 + np.abs(start))):
        bad.append(f"start state {s[0].tolist()} is not {start.tolist()}")
    if np.any(np.abs(p[-1] - rows[:, 3]) > 1e-9) or np.any(v[-1] != 0) or np.any(a[-1] != 0):
        bad.append(f"end state {s[-1].tolist()} is not the target {rows[:, 3].tolist()} at rest")
    # just before T the profile is already within a step's motion of the target
    k = int(np.floor(T / DT))
    near = np.abs(p[k] - rows[:, 3])
    if np.any(near > vmax * DT + 1e-9):
        bad.append(f"at t = {k * DT:.3f} s still {near.max():.3g} rad from the target")
    return bad


def check_refusals(dump, workdir):
    """NaN, non-positive limits and states outside the limits are refused."""
    good = [0.0, 0.5, 1.0, 1.0, 2.0, 10.0, 100.0]
    bad_rows = {
        "NaN position": [float("nan")] + good[1:],
        "zero v_max": good[:4] + [0.0] + good[5:],
        "negative j_max": good[:6] + [-1.0],
        "v0 above v_max": [0.0, 2.5] + good[2:],
        "a0 above a_max": [0.0, 0.0, 11.0] + good[3:],
        "v0 must pass v_max": [0.0, 1.9, 9.0] + good[3:],
    }
    cases = [np.array([r]) for r in bad_rows.values()]
    out = run_dump(dump, workdir, cases, "online_refusals")
    fails = []
    for (why, _), (rc, *_rest) in zip(bad_rows.items(), out):
        if rc >= 0:
            fails.append(f"{why}: not refused")
    return fails


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dump", required=True)
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--cases", type=int, default=400)
    ap.add_argument("--seed", type=int, default=18)
    args = ap.parse_args()
    cases = make_cases(args.seed, args.cases)
    out = run_dump(args.dump, args.workdir, cases, "online_cases")
    fails, worst = [], 0.0
    for k, (rows, (rc, T, tmin, s)) in enumerate(zip(cases, out)):
        if rc != 0:
            fails.append(f"case {k}: refused ({rc}) {rows.tolist()}")
            continue
        Tr = ruckig_duration(rows)
        rel = (T - Tr) / max(Tr, 1e-9)
        worst = max(worst, abs(rel))
        if abs(rel) > TOL_T and abs(T - Tr) > 1e-6:
            fails.append(f"case {k}: duration {T:.6f} s, ruckig {Tr:.6f} s ({100 * rel:+.3f} %) {rows.tolist()}")
        for b in check_samples(rows, T, s):
            fails.append(f"case {k}: {b}")
    fails += check_refusals(args.dump, args.workdir)
    print(f"{len(cases)} cases ({sum(len(r) for r in cases)} joints); "
          f"largest duration difference from ruckig {100 * worst:.4f} %")
    for f in fails[:40]:
        print("FAIL", f)
    if fails:
        print(f"{len(fails)} failures")
        return 1
    print("all within the limits, at the target, durations within 1 % of ruckig")
    return 0


if __name__ == "__main__":
    sys.exit(main())
