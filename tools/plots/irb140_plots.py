#!/usr/bin/env python3
"""irb140-plots: the thesis' figures and CSV files from LCM logs of runs (docs/monitoring.md).

From one or more logs written by `irb140-rt --log` (or lcm-logger):
  torque.png      commanded torque tau* per joint with the +-tau_max limits
  pose_error.png  TCP pose error per component: x, y, z and quaternion a, b, c, d
                  (desired - actual, quaternions sign-continuous and on the desired's side)
  circles.png     plan view (x-y) of the TCP path, desired vs actual, and a close-up around
                  the point of largest position error
  power.png       mechanical power sum(tau*_i * qd_i) over time (per joint for one log)
  manifest.json   every figure's axes with their lines and number of points
Two or more logs are drawn on the same axes (labels: --label, else the file names).
--csv CHANNEL writes OUT/CHANNEL.csv (columns: see --columns and docs/monitoring.md).
"""
import argparse
import csv
import json
import math
import os
import sys
import time

CH_JOINT = "IRB140_JOINT_STATE"
CH_CTRL = "IRB140_CONTROLLER_STATE"
CH_TCP = "IRB140_TCP_POSE"
CH_STATS = "IRB140_LOOP_STATS"
# |tau| limits of the reference IRB 140 (irb140_model_reference(), models/irb140.yaml), N*m.
REFERENCE_TAU_MAX = [150.0, 150.0, 150.0, 8.58, 8.58, 4.91]
FIGURES = ("torque", "pose_error", "circles", "power")


def find_types_dir(explicit):
    """The lcm-gen Python types: --types, $IRB140_LCM_PYTHON, or next to an installed script."""
    here = os.path.dirname(os.path.realpath(__file__))
    candidates = [explicit, os.environ.get("IRB140_LCM_PYTHON"),
                  os.path.join(here, "..", "share", "irb140", "python"),
                  os.path.join(here, "..", "..", "build", "lcm_types", "python")]
    for c in candidates:
        if c and os.path.isdir(os.path.join(c, "irb140_msg")):
            return os.path.abspath(c)
    sys.exit("irb140-plots: cannot find the generated LCM types (irb140_msg); give --types DIR "
             "(the build's lcm_types/python or the install's share/irb140/python)")


def load_types(types_dir):
    """The lcm-gen Python classes by fingerprint: {fingerprint: class}."""
    sys.path.insert(0, types_dir)
    import irb140_msg_index  # noqa: E402  (beside the lcm-gen types, lcm_types/)
    return irb140_msg_index.by_fingerprint()


# ---- CSV -----------------------------------------------------------------------------------

def flat_columns(cls, prefix=""):
    """Column names of a type: scalars as is, fixed arrays name_1..name_n, nested types
    prefix.field, variable-length arrays one column of space-separated values."""
    proto = cls()
    cols = []
    for f in cls.__slots__:
        v = getattr(proto, f)
        if hasattr(v, "__slots__"):
            cols += flat_columns(type(v), prefix + f + ".")
        elif not isinstance(v, (str, bytes)) and hasattr(v, "__iter__"):
            n = len(_seq(v))
            if n and not _is_variable(cls, f):
                cols += [f"{prefix}{f}_{i + 1}" for i in range(n)]
            else:
                cols.append(prefix + f)
        else:
            cols.append(prefix + f)
    return cols


_VARIABLE = {}


def _is_variable(cls, field):
    # lcm-gen initialises fixed arrays with their length, variable ones as [].
    key = (cls, field)
    if key not in _VARIABLE:
        _VARIABLE[key] = len(list(getattr(cls(), field))) == 0
    return _VARIABLE[key]


def _seq(v):
    """A field's array as a list (lcm-gen 1.3 decodes boolean arrays as a one-shot map)."""
    return v if isinstance(v, list) else list(v)


def flat_values(msg):
    vals = []
    for f in msg.__slots__:
        v = getattr(msg, f)
        if hasattr(v, "__slots__"):
            vals += flat_values(v)
        elif not isinstance(v, (str, bytes)) and hasattr(v, "__iter__"):
            v = _seq(v)
            if _is_variable(type(msg), f):
                vals.append(" ".join(str(x) for x in v))
            else:
                vals += [_cell(x) for x in v]
        else:
            vals.append(_cell(v))
    return vals


def normalize(msg):
    """Turn the one-shot map objects of lcm-gen 1.3's boolean arrays into lists, recursively."""
    for f in msg.__slots__:
        v = getattr(msg, f)
        if hasattr(v, "__slots__"):
            normalize(v)
        elif isinstance(v, map):
            setattr(msg, f, list(v))
    return msg


def _cell(x):
    if isinstance(x, bool):
        return int(x)
    if isinstance(x, float):
        return repr(x)
    if isinstance(x, bytes):
        return x.decode("utf-8", "replace")
    return x


# ---- reading logs --------------------------------------------------------------------------

class Progress:
    def __init__(self, name, size, quiet):
        self.name, self.size, self.quiet = name, max(size, 1), quiet
        self.tty = sys.stderr.isatty()
        self.last = -1
        self.next_line = 25
        self.t0 = time.monotonic()

    def update(self, pos, events):
        if self.quiet:
            return
        pct = int(100 * pos / self.size)
        if self.tty and pct != self.last:
            self.last = pct
            sys.stderr.write(f"\rreading {self.name}: {pct:3d} % ({events} events)")
            sys.stderr.flush()
        elif not self.tty and pct >= self.next_line and pct < 100:
            self.next_line = (pct // 25 + 1) * 25
            sys.stderr.write(f"reading {self.name}: {pct:3d} % ({events} events)\n")

    def done(self, events):
        if not self.quiet:
            sys.stderr.write(f"{chr(13) if self.tty else ''}reading {self.name}: 100 % ({events} events, "
                             f"{time.monotonic() - self.t0:.1f} s)\n")


class Run:
    """The decoded channels of one log that the figures need, as numpy arrays."""

    def __init__(self, path, label, by_fp, csv_channels, out_dir, quiet):
        import lcm
        import numpy as np
        self.path, self.label = path, label
        log = lcm.EventLog(path, "r")
        prog = Progress(os.path.basename(path), log.size(), quiet)
        joint, ctrl, tcp = [], [], []
        self.rate_hz = None
        self.counts = {}
        self.csv_files = {}
        writers = {}
        events = 0
        for ev in log:
            events += 1
            if events % 2000 == 0:
                prog.update(log.tell(), events)
            ch = ev.channel
            self.counts[ch] = self.counts.get(ch, 0) + 1
            want_csv = csv_channels is not None and ("all" in csv_channels or ch in csv_channels)
            if ch not in (CH_JOINT, CH_CTRL, CH_TCP, CH_STATS) and not want_csv:
                continue
            cls = by_fp.get(ev.data[:8])
            if cls is None:
                continue
            m = normalize(cls.decode(ev.data))
            if want_csv:
                w = writers.get(ch)
                if w is None:
                    fname = os.path.join(out_dir, f"{_safe(label)}-{ch}.csv" if self._multi else f"{ch}.csv")
                    fh = open(fname, "w", newline="")
                    w = writers[ch] = (fh, csv.writer(fh))
                    w[1].writerow(["log_utime", "channel"] + flat_columns(cls))
                    self.csv_files[ch] = fname
                w[1].writerow([ev.timestamp, ch] + flat_values(m))
            if ch == CH_JOINT:
                joint.append([m.cycle] + list(m.q) + list(m.qd) + list(m.torque))
            elif ch == CH_CTRL:
                ctrl.append([m.cycle, m.t, m.move_index] + list(m.q_des) + list(m.error) + list(m.tau_cmd)
                            + list(m.tau_raw) + [float(s) for s in m.saturated])
            elif ch == CH_TCP:
                tcp.append([m.cycle] + list(m.desired) + list(m.actual) + [m.position_error, m.orientation_error])
            elif ch == CH_STATS and m.rate_hz > 0:
                self.rate_hz = m.rate_hz
        log.close()
        for fh, _ in writers.values():
            fh.close()
        prog.done(events)
        self.events = events
        self.joint = np.array(joint, dtype=float).reshape(-1, 19)
        self.ctrl = np.array(ctrl, dtype=float).reshape(-1, 33)
        self.tcp = np.array(tcp, dtype=float).reshape(-1, 17)
        if self.rate_hz is None:
            self.rate_hz = 1000.0
        starts = [a[0, 0] for a in (self.joint, self.ctrl, self.tcp) if len(a)]
        self.cycle0 = min(starts) if starts else 0.0

    _multi = False

    def time(self, cycles):
        return (cycles - self.cycle0) / self.rate_hz


def _safe(s):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in s)


# ---- figures -------------------------------------------------------------------------------

def continuous_quaternions(desired, actual):
    """Desired quaternions made sign-continuous in time, actual ones on the desired's side."""
    import numpy as np
    d = desired.copy()
    for k in range(1, len(d)):
        if np.dot(d[k], d[k - 1]) < 0:
            d[k] = -d[k]
    a = actual.copy()
    flip = np.einsum("ij,ij->i", a, d) < 0
    a[flip] = -a[flip]
    return d, a


def decimate(n, max_points):
    if max_points <= 0 or n <= max_points:
        return slice(None)
    return slice(None, None, int(math.ceil(n / max_points)))


def fig_torque(runs, tau_max, max_points, plt):
    fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    for j, ax in enumerate(axes.T.flatten()):
        for r in runs:
            if not len(r.ctrl):
                continue
            s = decimate(len(r.ctrl), max_points)
            ax.plot(r.time(r.ctrl[s, 0]), r.ctrl[s, 21 + j], lw=0.8, label=r.label)
        ax.axhline(tau_max[j], color="r", ls="--", lw=0.8, label="limit")
        ax.axhline(-tau_max[j], color="r", ls="--", lw=0.8, label="_nolegend_")
        ax.set_title(f"joint {j + 1}")
        ax.set_ylabel("tau* [N*m]")
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize="small")
    fig.suptitle("Commanded joint torque")
    return fig


def fig_pose_error(runs, max_points, plt):
    import numpy as np
    fig, axes = plt.subplots(4, 2, figsize=(12, 10), sharex=True)
    names = ["x", "y", "z", "quaternion a", "quaternion b", "quaternion c", "quaternion d"]
    order = [axes[0, 0], axes[1, 0], axes[2, 0], axes[0, 1], axes[1, 1], axes[2, 1], axes[3, 1]]
    axes[3, 0].axis("off")
    for r in runs:
        if not len(r.tcp):
            continue
        d, a = continuous_quaternions(r.tcp[:, 4:8], r.tcp[:, 11:15])
        err = np.hstack([(r.tcp[:, 1:4] - r.tcp[:, 8:11]) * 1e6, d - a])
        s = decimate(len(r.tcp), max_points)
        t = r.time(r.tcp[s, 0])
        for k, ax in enumerate(order):
            ax.plot(t, err[s, k], lw=0.8, label=r.label)
    for k, ax in enumerate(order):
        ax.set_title(names[k])
        ax.set_ylabel("error [um]" if k < 3 else "error [-]")
        ax.grid(True, alpha=0.3)
    order[2].set_xlabel("time [s]")
    order[6].set_xlabel("time [s]")
    order[0].legend(fontsize="small")
    fig.suptitle("TCP pose error, desired - actual")
    return fig


def fig_circles(runs, max_points, plt):
    import numpy as np
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(13, 6))
    ref = next((r for r in runs if len(r.tcp)), None)
    if ref is not None:
        s = decimate(len(ref.tcp), max_points)
        ax.plot(ref.tcp[s, 1] * 1e3, ref.tcp[s, 2] * 1e3, "k--", lw=1.0, label="desired")
        # Around the largest position error, a window a few errors wide: the samples on either
        # side are drawn too so that the path crosses the window (axes limits clip).
        k = int(np.argmax(ref.tcp[:, 15]))
        cx, cy = ref.tcp[k, 1], ref.tcp[k, 2]
        w = max(3 * float(ref.tcp[k, 15]), 20e-6)
        sl = slice(max(k - 3, 0), k + 4)
        zoom.plot((ref.tcp[sl, 1] - cx) * 1e6, (ref.tcp[sl, 2] - cy) * 1e6, "k--", lw=1.0, marker=".",
                  label="desired")
        for r in runs:
            if not len(r.tcp):
                continue
            s = decimate(len(r.tcp), max_points)
            ax.plot(r.tcp[s, 8] * 1e3, r.tcp[s, 9] * 1e3, lw=0.8, label=f"actual {r.label}")
            i = int(np.argmin(np.hypot(r.tcp[:, 8] - cx, r.tcp[:, 9] - cy)))
            si = slice(max(i - 3, 0), i + 4)
            zoom.plot((r.tcp[si, 8] - cx) * 1e6, (r.tcp[si, 9] - cy) * 1e6, lw=0.8, marker=".",
                      label=f"actual {r.label}")
        ax.plot([cx * 1e3], [cy * 1e3], "ro", ms=4, label="close-up")
        ax.add_patch(matplotlib_rect((cx - 5e-3) * 1e3, (cy - 5e-3) * 1e3, 10.0))
        zoom.set_xlim(-w * 1e6, w * 1e6)
        zoom.set_ylim(-w * 1e6, w * 1e6)
        zoom.set_title(f"close-up at ({cx:.4f}, {cy:.4f}) m: largest error {ref.tcp[k, 15] * 1e6:.1f} um")
    ax.set_title("Plan view of the TCP path")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_aspect("equal", adjustable="datalim")
    zoom.set_xlabel("x - x0 [um]")
    zoom.set_ylabel("y - y0 [um]")
    zoom.set_aspect("equal", adjustable="box")
    for a in (ax, zoom):
        a.grid(True, alpha=0.3)
        a.legend(fontsize="small")
    return fig


def matplotlib_rect(x, y, size):
    from matplotlib.patches import Rectangle
    return Rectangle((x, y), size, size, fill=False, ec="r", lw=0.8)


def mech_power(r):
    """tau*_i * qd_i per control cycle (controller state and joint state of the same cycle)."""
    import numpy as np
    if not len(r.ctrl) or not len(r.joint):
        return np.zeros(0), np.zeros((0, 6))
    jc = r.joint[:, 0]
    idx = np.searchsorted(jc, r.ctrl[:, 0])
    idx = np.clip(idx, 0, len(jc) - 1)
    ok = jc[idx] == r.ctrl[:, 0]
    p = r.ctrl[ok, 21:27] * r.joint[idx[ok], 7:13]
    return r.ctrl[ok, 0], p


def fig_power(runs, max_points, plt):
    fig, ax = plt.subplots(figsize=(12, 5))
    for r in runs:
        cyc, p = mech_power(r)
        if not len(cyc):
            continue
        s = decimate(len(cyc), max_points)
        t = r.time(cyc[s])
        if len(runs) == 1:
            for j in range(6):
                ax.plot(t, p[s, j], lw=0.6, label=f"joint {j + 1}")
        ax.plot(t, p[s].sum(axis=1), lw=1.2, color="k" if len(runs) == 1 else None,
                label="total" if len(runs) == 1 else f"total {r.label}")
    ax.set_title("Mechanical power, sum of tau*_i * qd_i")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("power [W]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", ncol=2)
    return fig


def describe(fig, file):
    axes = []
    for ax in fig.axes:
        if not ax.axison:
            continue
        lines = [{"label": ln.get_label(), "points": int(len(ln.get_xdata()))} for ln in ax.get_lines()]
        axes.append({"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(), "lines": lines})
    return {"file": os.path.basename(file), "axes": axes}


def model_tau_max(path):
    if not path:
        return REFERENCE_TAU_MAX
    import yaml
    with open(path) as fh:
        doc = yaml.safe_load(fh)
    return [float(link["limits"]["tau_max"]) for link in doc["links"]]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="irb140-plots", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("logs", nargs="+", metavar="LOG", help="LCM log files (irb140-rt --log, lcm-logger)")
    ap.add_argument("-o", "--out", default="plots", help="output folder (default: plots)")
    ap.add_argument("-l", "--label", action="append", help="a label per log, in order (default: file names)")
    ap.add_argument("--csv", action="append", metavar="CHANNEL",
                    help="write OUT/CHANNEL.csv of that channel (repeatable; 'all': every channel)")
    ap.add_argument("--csv-only", action="store_true", help="write the CSV files, no figures")
    ap.add_argument("--columns", metavar="TYPE", help="print the CSV columns of a type (e.g. joint_state_t) and exit")
    ap.add_argument("--figures", default=",".join(FIGURES), help="comma-separated subset of " + ", ".join(FIGURES))
    ap.add_argument("-m", "--model", help="model file for the torque limits (default: the reference IRB 140)")
    ap.add_argument("--max-points", type=int, default=200000,
                    help="decimate lines longer than this (default 200000; 0: never)")
    ap.add_argument("--dpi", type=int, default=110)
    ap.add_argument("--types", help="folder of the lcm-gen Python types (irb140_msg)")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    if argv is None:
        argv = sys.argv[1:]
    if "--columns" in argv:  # no log needed
        i = argv.index("--columns")
        if i + 1 >= len(argv):
            ap.error("--columns needs a type name")
        types = argv[i + 1]
        by_fp = load_types(find_types_dir(_opt(argv, "--types")))
        cls = next((c for c in by_fp.values() if c.__name__ == types), None)
        if cls is None:
            sys.exit(f"irb140-plots: no type {types}; types: " + ", ".join(sorted(c.__name__ for c in by_fp.values())))
        print(",".join(["log_utime", "channel"] + flat_columns(cls)))
        return 0
    a = ap.parse_args(argv)
    figures = [f for f in a.figures.split(",") if f]
    bad = [f for f in figures if f not in FIGURES]
    if bad:
        ap.error(f"unknown figure {bad[0]}; figures: {', '.join(FIGURES)}")
    labels = a.label or []
    if len(labels) > len(a.logs):
        ap.error("more --label than logs")
    labels += [os.path.splitext(os.path.basename(p))[0] for p in a.logs[len(labels):]]
    for p in a.logs:
        if not os.path.isfile(p):
            sys.exit(f"irb140-plots: {p}: no such file")
    by_fp = load_types(find_types_dir(a.types))
    os.makedirs(a.out, exist_ok=True)
    Run._multi = len(a.logs) > 1
    runs = [Run(p, lab, by_fp, a.csv, a.out, a.quiet) for p, lab in zip(a.logs, labels)]
    manifest = {"logs": [{"path": r.path, "label": r.label, "events": r.events, "rate_hz": r.rate_hz,
                          "channels": r.counts, "csv": r.csv_files} for r in runs], "figures": {}}
    if not a.csv_only:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        tau_max = model_tau_max(a.model)
        makers = {"torque": lambda: fig_torque(runs, tau_max, a.max_points, plt),
                  "pose_error": lambda: fig_pose_error(runs, a.max_points, plt),
                  "circles": lambda: fig_circles(runs, a.max_points, plt),
                  "power": lambda: fig_power(runs, a.max_points, plt)}
        for name in figures:
            if not a.quiet:
                sys.stderr.write(f"rendering {name}.png\n")
            fig = makers[name]()
            fig.tight_layout()
            file = os.path.join(a.out, f"{name}.png")
            manifest["figures"][name] = describe(fig, file)
            fig.savefig(file, dpi=a.dpi)
            plt.close(fig)
    with open(os.path.join(a.out, "manifest.json"), "w") as fh:
        json.dump(manifest, fh, indent=1)
    if not a.quiet:
        n = len(manifest["figures"])
        c = sum(len(r.csv_files) for r in runs)
        sys.stderr.write(f"irb140-plots: {n} figures, {c} CSV files in {a.out}\n")
    return 0


def _opt(argv, name):
    return argv[argv.index(name) + 1] if name in argv and argv.index(name) + 1 < len(argv) else None


if __name__ == "__main__":
    sys.exit(main())
