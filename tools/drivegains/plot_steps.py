#!/usr/bin/env python3
"""Step responses of the drives' position loops at each joint's smallest and largest workspace
inertia, from `irb140-drive-gains --csv FILE` (docs/controllers.md, "Drive loops").

    build/tools/irb140-drive-gains --model build/identify/identified.yaml --csv build/drive-steps.csv
    build/venv/bin/python tools/drivegains/plot_steps.py build/drive-steps.csv docs/figures/drive-steps.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    with open(src) as f:
        rows = list(csv.reader(f))
    head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    t = [r[0] * 1e3 for r in data]
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, sharey=True)
    for j in range(6):
        ax = axes[j // 3][j % 3]
        for k, style in ((1 + 2 * j, "-"), (2 + 2 * j, "--")):
            ax.plot(t, [r[k] for r in data], style, label=head[k].split("_")[1] + " inertia")
        ax.axhspan(0.98, 1.02, color="0.9")
        ax.set_xlim(0, 60)
        ax.set_title(f"joint {j + 1}")
        ax.grid(True, alpha=0.3)
        if j >= 3:
            ax.set_xlabel("t [ms]")
        if j % 3 == 0:
            ax.set_ylabel("q / step")
    axes[0][0].legend()
    fig.suptitle("drive position loop, small-signal step (8 kHz loops, current lag, workspace min/max inertia)")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_steps.py STEPS.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
