#!/usr/bin/env python3
"""The timing layer (lib/include/irb140/timing/timing.h) against toppra (PyPI, Pham & Pham's
TOPP-RA) on the same paths, grid and limits.

For each program, irb140-topp-export writes every time-optimal move's sampled joint path
(q, q', q'' at s_i = i/N), the limits its solver used and its profile ṡ_i. toppra gets that
path (a geometric path that returns the exported samples at the grid points), the same grid,
joint velocity and acceleration limits and a torque limit whose inverse dynamics is
Pinocchio's RNEA on the same robot (python/tests/test_pinocchio.py builds it from the model's
description): an independent dynamics and an independent solver. Asserted per move:
  - the library's duration is within 1 % of toppra's, or shorter and the whole program
    verified by the library (trajectory checker every 1 ms and RNEA torques, "verified");
  - the library's profile meets every limit at both ends of every grid interval with
    Pinocchio's torques (relative slack 1e-6);
and for the program: irb140_timing_apply() verified it.

Usage: test_toppra.py --export irb140-topp-export [--grid N] PROGRAM.yaml...
Exit status 0 when every check holds.
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

SOURCE = os.environ.get("IRB140_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "python", "tests"))

import irb140  # noqa: E402
import pinocchio as pin  # noqa: E402
import toppra  # noqa: E402
import toppra.algorithm as talgo  # noqa: E402
import toppra.constraint as tcon  # noqa: E402
from test_pinocchio import pinocchio_of  # noqa: E402


class GridPath(toppra.interpolator.AbstractGeometricPath):
    """The exported joint path: q, q', q'' at the grid points s_i = i/N (only there)."""

    def __init__(self, q, dq, ddq):
        self.tab = [np.asarray(q), np.asarray(dq), np.asarray(ddq)]
        self.n = len(q) - 1

    def __call__(self, s, order=0):
        s = np.asarray(s, dtype=float)
        i = np.rint(s * self.n).astype(int)
        if np.any(np.abs(i - s * self.n) > 1e-9):
            raise ValueError("GridPath is evaluated only at its grid points")
        return self.tab[order][i]

    @property
    def dof(self):
        return self.tab[0].shape[1]

    @property
    def path_interval(self):
        return np.array([0.0, 1.0])


def duration(sd, ds):
    sd = np.asarray(sd)
    return float(np.sum(2.0 * ds / (sd[:-1] + sd[1:])))


def toppra_profile(seg, lim, pm):
    """toppra's ṡ on the segment's grid, interpolation discretisation as the library's."""
    n = seg["grid"]
    ss = np.linspace(0.0, 1.0, n + 1)
    path = GridPath(seg["q"], seg["dq"], seg["ddq"])
    pd = pm.createData()
    qd, qdd, tau = (np.asarray(lim[k]) for k in ("qd_max", "qdd_max", "tau_max"))
    interp = tcon.DiscretizationType.Interpolation
    cons = [
        tcon.JointVelocityConstraint(np.stack([-qd, qd], axis=1)),
        tcon.JointAccelerationConstraint(np.stack([-qdd, qdd], axis=1), discretization_scheme=interp),
        tcon.JointTorqueConstraint(lambda q, v, a: pin.rnea(pm, pd, q, v, a), np.stack([-tau, tau], axis=1),
                                   np.zeros(len(tau)), discretization_scheme=interp),
    ]
    algo = talgo.TOPPRA(cons, path, gridpoints=ss, solver_wrapper="seidel")
    sdd, sd, _, _ = algo.compute_parameterization(0.0, 0.0, return_data=True)
    if sd is None:
        raise RuntimeError(f"toppra found no profile for {seg['name']}")
    return np.asarray(sd)


def worst_excess(seg, lim, pm):
    """Largest relative excess over a limit of the library's profile, at both ends of every
    interval (u_i with x_i and with x_{i+1}), torques by Pinocchio."""
    n = seg["grid"]
    ds = 1.0 / n
    q, dq, ddq = (np.asarray(seg[k]) for k in ("q", "dq", "ddq"))
    x = np.asarray(seg["sd"]) ** 2
    u = (x[1:] - x[:-1]) / (2.0 * ds)
    pd = pm.createData()
    qd, qdd, tau = (np.asarray(lim[k]) for k in ("qd_max", "qdd_max", "tau_max"))
    worst = -np.inf
    for i in range(n):
        for j in (i, i + 1):
            v = dq[j] * np.sqrt(x[j])
            a = dq[j] * u[i] + ddq[j] * x[j]
            t = pin.rnea(pm, pd, q[j], v, a)
            worst = max(worst, np.max(np.abs(v) / qd), np.max(np.abs(a) / qdd), np.max(np.abs(t) / tau))
    return worst - 1.0


def check_program(export, program, grid, pm):
    out = subprocess.run([export, program, "--grid", str(grid)], check=True, capture_output=True, text=True)
    data = json.loads(out.stdout)
    ok = True
    print(f"{os.path.basename(program)}: grid {grid}, limits x{data['scale']:.2f}")
    print(f"  {'move':<14} {'library s':>10} {'toppra s':>10} {'diff %':>8} {'excess':>10}")
    for seg in data["segments"]:
        t_lib = seg["duration"]
        t_top = duration(toppra_profile(seg, data, pm), 1.0 / seg["grid"])
        rel = (t_lib - t_top) / t_top
        excess = worst_excess(seg, data, pm)
        good = (abs(rel) <= 0.01 or (rel < 0 and data["verified"])) and excess <= 1e-6
        ok &= good
        print(f"  {seg['name']:<14} {t_lib:10.5f} {t_top:10.5f} {100 * rel:8.4f} {excess:10.2e}"
              f"{'' if good else '  FAIL'}")
    print(f"  whole program: verified {data['verified']} {data['reason']}, {data['total_duration']:.4f} s")
    return ok and data["verified"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--export", required=True)
    ap.add_argument("--grid", type=int, default=400)
    ap.add_argument("programs", nargs="+")
    args = ap.parse_args()
    model = irb140.Model.reference()
    pm, _ = pinocchio_of(model)
    ok = all([check_program(args.export, p, args.grid, pm) for p in args.programs])
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
