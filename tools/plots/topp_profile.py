#!/usr/bin/env python3
"""The velocity profile ṡ(s) of time-optimal moves against their limit curves, as toppra users
draw it: for each move of a program at `speed: max`, the library's profile (timing.h), the
maximum velocity curve (the largest ṡ any s̈ allows at s under the joint velocity,
acceleration and torque limits) and the top of the controllable sets (the largest ṡ from
which the move can still stop at its end). Input: the JSON of irb140-topp-export.

Usage: topp_profile.py EXPORT.json OUT.png [--moves N]   (first N moves, default 3)
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("export")
    ap.add_argument("out")
    ap.add_argument("--moves", type=int, default=3)
    args = ap.parse_args()
    with open(args.export) as f:
        data = json.load(f)
    segs = data["segments"][: args.moves]
    fig, axes = plt.subplots(1, len(segs), figsize=(4.2 * len(segs), 3.6), squeeze=False)
    for ax, seg in zip(axes[0], segs):
        s = np.linspace(0.0, 1.0, seg["grid"] + 1)
        mvc = np.asarray(seg["sd_mvc"])
        top = max(np.max(seg["sd_controllable"]), np.max(seg["sd"])) * 1.6
        ax.plot(s, np.minimum(mvc, top), "k--", lw=1, label="max. velocity curve")
        ax.plot(s, seg["sd_controllable"], color="0.6", lw=1, label="controllable sets' top")
        ax.plot(s, seg["sd"], "C0", lw=1.8, label="profile ṡ(s)")
        ax.set_ylim(0.0, top)
        ax.set_xlabel("path parameter s")
        ax.set_title(f"{seg['name']}: {seg['duration']:.3f} s")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("ṡ [1/s]")
    axes[0][0].legend(loc="upper left", fontsize=8)
    fig.suptitle(f"{data['program']}: limits x{data['scale']:.2f} (joint velocity, acceleration, torque)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
