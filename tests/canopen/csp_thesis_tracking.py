#!/usr/bin/env python3
"""The thesis program in CSP (or CSV) on irb140-plant's CiA 402 drives, python-canopen as the
master (no executive): how closely the drives' own 8 kHz loops track the 1 kHz targets.

The plant runs in lockstep (realistic profile by default) with --bus-file; the master
configures the drives as plant_canopen_interop.py does (RPDO1 = 0x6040, 0x607A, 0x60B2), holds
the start pose, then each cycle k sends 0x607A = q_ref((k+1)·T) (the position for the next
SYNC, increments: round(q·N·counts/2π)) and, with --torque-ff, 0x60B2 = the identified
model's inverse dynamics (RNEA with armature and friction) at (k+½)·T in per mille of
0x6076·N, then SYNC. --mode csv: RPDO1 = 0x6040, 0x60FF, 0x60B2 and 0x60FF = the period's mean
velocity (q_ref((k+1)·T) − q_ref(k·T))/T in increments/s (no position loop in the drive: what
the velocity loop's integral holds). From the plant's ground truth: the max and RMS joint error and the TCP
(flange) position error by the library's FK against the trajectory's.

    build/venv/bin/python tests/canopen/csp_thesis_tracking.py --build build [--torque-ff MODEL] [--mode csv]
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile
import threading

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plant_canopen_interop as interop  # noqa: E402
import canopen  # noqa: E402
import yaml  # noqa: E402
from canopen.profiles.p402 import BaseNode402  # noqa: E402


def start_plant(a, q0_deg, truth):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    args = [os.path.join(a.build, "plant_ode", "irb140-plant"), "--bus-file", os.path.join(root, "models/irb140-bus.yaml"),
            "--bus", f"udp://{interop.GROUP}:{a.port},udp://{interop.GROUP}:{a.port + 1}", "--lockstep",
            "--q0", ",".join(f"{x:.12f}" for x in q0_deg), "--truth", truth, "--profile", a.profile] + a.plant_arg
    p = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
    lines = []
    while len([ln for ln in lines if "CANopen bus" in ln]) < 2:
        line = p.stderr.readline()
        if not line:
            raise RuntimeError("plant exited: " + "".join(lines))
        lines.append(line)
    threading.Thread(target=lambda: [sys.stderr.write(ln) for ln in p.stderr], daemon=True).start()
    return p


def csv_mapping():
    """interop's configuration with RPDO1 = 0x6040, 0x60FF, 0x60B2 (its CSP mapping's checks off)."""
    def remap(node):
        node.pdo.read()
        r = node.rpdo[1]
        r.clear()
        for index in (0x6040, 0x60FF, 0x60B2):
            r.add_variable(index)
        r.trans_type = 255
        r.enabled = True
        r.save()
    interop.remap = remap
    interop.check = lambda *args, **kw: None


def hold(nodes, lock, cycles):
    """OPERATION ENABLED at zero velocity for `cycles` SYNCs (interop.enable_and_hold for CSV)."""
    for _ in range(3):
        lock.cycle()
    lock.start()
    for node in nodes:
        node.state = "OPERATION ENABLED"
    while lock.cycles < cycles:
        threading.Event().wait(0.05)
    lock.halt()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--port", type=int, default=47330)
    ap.add_argument("--profile", default="realistic")
    ap.add_argument("--mode", choices=("csp", "csv"), default="csp")
    ap.add_argument("--plant-arg", action="append", default=[], help="an extra irb140-plant argument (repeat)")
    ap.add_argument("--dump", metavar="FILE", help="write t, joint errors [rad] and TCP error [um] per period")
    ap.add_argument("--torque-ff", metavar="MODEL", help="model file for the torque feed-forward (0x60B2)")
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import irb140
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with open(os.path.join(root, "models/irb140-bus.yaml")) as f:
        bus = yaml.safe_load(f)
    with open(os.path.join(root, "models/irb140-drives.yaml")) as f:
        prof = yaml.safe_load(f)["profiles"][a.profile]["joints"]
    model = irb140.Model.load(os.path.join(root, "models/irb140.yaml")) if hasattr(irb140.Model, "load") else irb140.Model.reference()
    data = model.create_data()
    traj = irb140.Trajectory(model, irb140.Program.thesis())
    ff = None
    if a.torque_ff:
        ff = irb140.Model.load(a.torque_ff)
        ffd = ff.create_data()
    T = 1e-3
    n = int(round(traj.duration / T))
    ref = traj.sample(np.arange(n + 1) * T)
    inc = [p["gear_ratio"] * p["encoder_counts"] / (2 * math.pi) for p in prof]
    unit = [p["gear_ratio"] * p["rated_torque"] / 1000.0 for p in prof]  # joint N·m per mille
    bus_of, _ = interop.layout(bus)
    eds = os.path.join(root, "models/irb140-drive.eds")
    truth = os.path.join(tempfile.mkdtemp(), "truth.txt")
    nets = []
    for k in range(2):
        net = canopen.Network()
        net.connect(interface="udp_multicast", channel=interop.GROUP, port=a.port + k, hop_limit=0)
        nets.append(net)
    plant = start_plant(a, np.degrees(ref["q"][0]), truth)
    try:
        interop.boot_all(nets, bus_of)
        nodes = [BaseNode402(i, eds) for i in range(1, 7)]
        for node in nodes:
            nets[bus_of[node.id]].add_node(node)
        if a.mode == "csv":
            csv_mapping()
        hb = interop.configure(nodes, nets, bus, bus_of, interop.canopen.import_od(eds, 1)[0x1008].default)
        lock = interop.Lockstep(nets)
        if a.mode == "csv":
            for node in nodes:
                node.sdo[0x6060].raw = 9
                node.rpdo[1]["Target velocity"].raw = 0
            hold(nodes, lock, 300)
        else:
            interop.enable_and_hold(nodes, lock, 300)
        t_start = lock.cycles * T
        for k in range(n):
            tau = None
            if ff is not None:
                tm = (k + 0.5) * T
                s = traj.sample(tm)
                tau = irb140.rnea(ff, ffd, s["q"], s["qd"], s["qdd"])
            for j, node in enumerate(nodes):
                if a.mode == "csv":
                    node.rpdo[1]["Target velocity"].raw = int(round((ref["q"][k + 1][j] - ref["q"][k][j]) / T * inc[j]))
                else:
                    node.rpdo[1]["Target position"].raw = int(round(ref["q"][k + 1][j] * inc[j]))
                node.rpdo[1]["Torque offset"].raw = 0 if tau is None else int(max(-32767, min(32767, round(tau[j] / unit[j]))))
                node.rpdo[1].transmit()
            lock.cycle()
        for t in hb:
            t.stop()
        plant.terminate()
        plant.wait(10)
    finally:
        if plant.poll() is None:
            plant.kill()
        for net in nets:
            net.disconnect()
    rows = np.loadtxt(truth)
    sel = (rows[:, 0] > t_start + 0.5 * T) & (rows[:, 0] < t_start + (n + 0.5) * T)
    rows = rows[sel]
    k = np.rint((rows[:, 0] - t_start) / T).astype(int)
    q = rows[:, 1:7]
    e = q - ref["q"][k]
    p_true = irb140.fk_pose(model, data, q)[:, :3]
    p_ref = ref["pose"][k][:, :3]
    tcp = np.linalg.norm(p_true - p_ref, axis=1) * 1e6
    cur = np.abs(rows[:, 25:31]).max(0)
    if a.dump:
        np.savetxt(a.dump, np.column_stack([k * T, e, tcp]), fmt="%.9g")
    print(f"{a.mode.upper()} thesis program, profile {a.profile}, torque feed-forward: {a.torque_ff or 'none'}; {len(k)} periods")
    print("max |q - q_ref| [urad] per joint: " + " ".join(f"{1e6 * x:.1f}" for x in np.abs(e).max(0)))
    print(f"TCP error: max {tcp.max():.1f} um, RMS {math.sqrt((tcp ** 2).mean()):.1f} um")
    print("max |e - e(start)| [urad] per joint (CSV: the offset the hold left removed): "
          + " ".join(f"{1e6 * x:.1f}" for x in np.abs(e - e[0]).max(0)))
    print("peak |current| [A] per joint: " + " ".join(f"{x:.2f}" for x in cur))
    return 0


if __name__ == "__main__":
    sys.exit(main())
