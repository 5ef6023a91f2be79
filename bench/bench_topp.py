#!/usr/bin/env python3
"""Time-optimal path parameterisation: seconds per path, the library (timing.h, in C) against
toppra (PyPI; Python with its Cython "seidel" solver), on the same paths, grid and limits.

Library: irb140-topp-export --repeat R times each move's whole parameterisation (the path
sampled at the grid by IK and differential IK, the constraint rows by RNEA, the TOPP-RA
passes) and reports the fastest run. toppra: the constraints (velocity, acceleration,
torque by Pinocchio's RNEA) built on the exported joint path and compute_parameterization()
on the same grid, the fastest of R runs. The path's sampling is in the library's time and not
in toppra's (toppra is given the sampled path): the last column compares like with like,
the library's time without its path sampling (timed separately, the same IK and rates).
Goal: the library >= 20x faster. Not a test (docs/performance.md: run alone).

Usage: bench_topp.py --build BUILD [--grid N] [--rounds R] [PROGRAM.yaml...]
(`make bench-topp`; default programs: trajectories/thesis_max.yaml, rapid_max.yaml)
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "timing"))
os.environ.setdefault("IRB140_SOURCE_DIR", SOURCE)

import irb140  # noqa: E402
from test_toppra import pinocchio_of, toppra_profile  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", required=True)
    ap.add_argument("--grid", type=int, default=400)
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("programs", nargs="*", default=[os.path.join(SOURCE, "trajectories", f)
                                                    for f in ("thesis_max.yaml", "rapid_max.yaml")])
    args = ap.parse_args()
    export = os.path.join(args.build, "tests", "irb140-topp-export")
    pm, _ = pinocchio_of(irb140.Model.reference())
    print(f"grid {args.grid}, fastest of {args.rounds} runs, seconds per path")
    print(f"{'program':<18} {'move':<14} {'library ms':>11} {'toppra ms':>10} {'ratio':>7} "
          f"{'lib w/o path ms':>16} {'ratio':>7}")
    ratios, like = [], []
    for prog in args.programs:
        out = subprocess.run([export, prog, "--grid", str(args.grid), "--repeat", str(args.rounds)],
                             check=True, capture_output=True, text=True)
        data = json.loads(out.stdout)
        for seg in data["segments"]:
            best = float("inf")
            for _ in range(args.rounds):
                t0 = time.perf_counter()
                toppra_profile(seg, data, pm)
                best = min(best, time.perf_counter() - t0)
            ratios.append(best / seg["seconds"])
            own = max(seg["seconds"] - seg["seconds_path"], 1e-9)
            like.append(best / own)
            print(f"{os.path.basename(prog):<18} {seg['name']:<14} {1e3 * seg['seconds']:11.3f} "
                  f"{1e3 * best:10.3f} {ratios[-1]:7.1f} {1e3 * own:16.3f} {like[-1]:7.1f}")
    for name, r in (("whole", ratios), ("without the path's sampling", like)):
        r.sort()
        print(f"ratio toppra/library, {name}: min {r[0]:.1f}, median {r[len(r) // 2]:.1f} (goal >= 20)")


if __name__ == "__main__":
    main()
