#!/usr/bin/env python3
"""python-canopen as the CiA 301/402 master of irb140-plant's six CiA 402 drives.

The plant runs in lockstep with --bus-file models/irb140-bus.yaml on two user-space buses
(python-can's udp_multicast format; the nodes on the buses the bus file says).
python-canopen (an independent CANopen implementation: RemoteNode / BaseNode402 over the
drive's EDS models/irb140-drive.eds) is the master:

 1. NMT reset communication (broadcast) -> a boot-up message (0x700 + node, data 00) from each
    of the six nodes, on its own bus.
 2. SDO uploads: 0x1000 = 0x00020192 (CiA 402 servo drive), 0x1018.1..3 = the bus file's
    identity, 0x1008 (segmented: longer than 4 bytes) = the EDS's device name.
 3. PDO remapping through SDO (python-canopen pdo.read() / save(), CiA 301's order):
    RPDO1 to the bus file's CSP mapping (0x6040, 0x607A, 0x60B2), TPDO3 = 0x6061 + 0x6077
    every SYNC; read back by a fresh pdo.read().
 4. 0x6060 = 8 (CSP), master heartbeat consumer 0x1016.1 = (127 << 16) | 100 ms, NMT start.
 5. A lockstep executive: each cycle a SYNC (with counter, 0x1019 = 12) on both buses, then
    wait for TIME (0x100) on both, which ends the plant's answer. BaseNode402's state machine
    takes every node to OPERATION ENABLED with the target = the position at start.
 6. After 1500 cycles holding the pose against gravity: the TPDO values python-canopen
    decoded equal the plant's ground truth (--truth) of the last period: 0x6064 =
    floor(q·N·counts/2π) exactly (N, counts from 0x6091/0x608F read by SDO), 0x6077 =
    the truth's motor torque in per mille of 0x6076 within half an LSB + rounding, 0x6061 = 8
    in the remapped TPDO3; TPDO2 (0x606C) only every 4th SYNC from the SYNC whose counter is
    the node's position on its bus (bus file: sync_start position).
 7. A forced fault: the master's heartbeat on bus B stops; the nodes on bus B send EMCY
    0x8130 (heartbeat error, error register bit 4) and the others do not.
Exit status 0 when every check passed.
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile
import threading
import time

import can
import canopen
import yaml
from canopen.profiles.p402 import BaseNode402

GROUP = "239.255.40.1"
results = {"passed": 0, "failed": 0}


def check(what, ok, detail=""):
    if ok:
        results["passed"] += 1
    else:
        results["failed"] += 1
        print(f"FAIL {what} {detail}")


class Lockstep:
    """SYNC on every bus, then wait for the plant's TIME on every bus."""

    def __init__(self, nets):
        self.nets = nets
        self.time_seen = [threading.Event() for _ in nets]
        self.counter = 0
        self.cycles = 0
        self.sync_log = []  # (counter, {node: set of COB-IDs seen})
        self.frames = {}
        for k, net in enumerate(nets):
            net.subscribe(0x100, lambda cob, data, ts, k=k: self.time_seen[k].set())
            for n in range(1, 7):
                for base in (0x180, 0x280, 0x380):
                    net.subscribe(base + n, self.on_tpdo)
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.thread = None

    def on_tpdo(self, cob, data, ts):
        with self.lock:
            self.frames.setdefault(cob, 0)
            self.frames[cob] += 1

    def cycle(self):
        self.counter = self.counter % 12 + 1
        with self.lock:
            self.frames = {}
        for e in self.time_seen:
            e.clear()
        for net in self.nets:
            net.send_message(0x080, bytes([self.counter]))
        for e in self.time_seen:
            if not e.wait(2.0):
                raise RuntimeError("no TIME from the plant within 2 s")
        with self.lock:
            self.sync_log.append((self.counter, dict(self.frames)))
        self.cycles += 1

    def run(self):
        while not self.stop.is_set():
            self.cycle()

    def start(self):
        self.stop.clear()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def halt(self):
        self.stop.set()
        self.thread.join()


def start_plant(a, truth):
    specs = ",".join(f"udp://{GROUP}:{a.port + k}" for k in range(a.buses))
    args = [a.plant, "--bus-file", a.bus_file, "--bus", specs,
            "--lockstep", "--q0", "0,20,-30,0,40,0", "--truth", truth, "--model", a.model, "--drives", a.drives]
    p = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
    lines = []
    while len([l for l in lines if "CANopen bus" in l]) < a.buses:
        line = p.stderr.readline()
        if not line:
            raise RuntimeError("plant exited: " + "".join(lines))
        lines.append(line)
    threading.Thread(target=lambda: [sys.stderr.write(l) for l in p.stderr], daemon=True).start()
    return p


def boot_all(nets, bus_of):
    booted = {}
    for k, net in enumerate(nets):
        for n in range(1, 7):
            net.subscribe(0x700 + n, lambda cob, data, ts, k=k: booted.setdefault(cob - 0x700, (k, bytes(data)))
                          if data == b"\x00" else None)
    for net in nets:
        net.nmt.send_command(0x82)  # reset communication, all nodes
    end = time.monotonic() + 5
    while len(booted) < 6 and time.monotonic() < end:
        time.sleep(0.01)
    for n in range(1, 7):
        got = booted.get(n)
        check(f"node {n} boot-up after NMT reset communication", got is not None)
        if got:
            check(f"node {n} boot-up on bus {bus_of[n]}", got[0] == bus_of[n], f"came on bus {got[0]}")


def check_sdo(node, bus, eds_name):
    d = bus["drives"]
    check(f"node {node.id} 0x1000", node.sdo[0x1000].raw == 0x00020192, hex(node.sdo[0x1000].raw))
    check(f"node {node.id} 0x1018.1 vendor", node.sdo[0x1018][1].raw == d["vendor_id"])
    check(f"node {node.id} 0x1018.2 product", node.sdo[0x1018][2].raw == d["product_code"])
    check(f"node {node.id} 0x1018.3 revision major", node.sdo[0x1018][3].raw >> 16 == d["revision_major"])
    name = node.sdo[0x1008].raw
    check(f"node {node.id} 0x1008 (segmented upload)", name == eds_name and len(name) > 4, repr(name))


def remap(node):
    node.pdo.read()
    r = node.rpdo[1]
    r.clear()
    for index in (0x6040, 0x607A, 0x60B2):
        r.add_variable(index)
    r.trans_type = 255
    r.enabled = True
    r.save()
    t = node.tpdo[3]
    t.clear()
    t.add_variable(0x6061)
    t.add_variable(0x6077)
    t.cob_id = 0x380 + node.id
    t.trans_type = 1
    t.enabled = True
    t.save()
    node.pdo.read()  # read back what the drive holds
    got = [(v.index, v.length) for v in node.tpdo[3].map]
    check(f"node {node.id} TPDO3 remapped", got == [(0x6061, 8), (0x6077, 16)], str(got))
    got = [(v.index, v.length) for v in node.rpdo[1].map]
    check(f"node {node.id} RPDO1 remapped", got == [(0x6040, 16), (0x607A, 32), (0x60B2, 16)], str(got))
    check(f"node {node.id} TPDO3 every SYNC", node.tpdo[3].trans_type == 1)


def last_truth(path, dof=6):
    with open(path) as f:
        rows = [l.split() for l in f if not l.startswith("#")]
    r = [float(x) for x in rows[-1]]
    return r[1:1 + dof], r[1 + 2 * dof:1 + 3 * dof]  # q, tau_motor


def check_tpdo2_phase(log, bus, positions):
    """TPDO2 (0x280 + n) at the SYNCs the bus file gives: every N-th (its transmission type),
    from the SYNC whose counter is the node's position when sync_start is "position"."""
    tpdo2 = bus["drives"]["tpdo"][1]
    every = tpdo2["transmission"]
    for n in range(1, 7):
        first = positions[n] if tpdo2.get("sync_start") == "position" else 1
        counters = [c for c, frames in log if frames.get(0x280 + n)]
        want = [c for c, _ in log if (c - first) % every == 0]
        check(f"node {n} TPDO2 at counters = {first} mod {every}", counters == want and len(counters) >= 12 // every,
              f"{counters[-12:]} vs {want[-12:]}")


def check_truth(nodes, truth):
    q, tau = last_truth(truth)
    for node in nodes:
        i = node.id - 1
        counts, gear, rated = node.counts, node.gear, node.rated
        pos = node.tpdo[1]["Position actual value"].raw
        want = math.floor(q[i] * gear * counts / (2 * math.pi))
        check(f"node {node.id} 0x6064 = truth", pos == want, f"{pos} vs {want}")
        t = node.tpdo[1]["Torque actual value"].raw
        want_t = tau[i] / gear / rated * 1e3
        check(f"node {node.id} 0x6077 = truth torque", abs(t - want_t) <= 0.5 + 1e-6, f"{t} vs {want_t:.3f}")


def read_scaling(node):
    """Increments per motor revolution, gear ratio, rated torque (N·m at the motor), by SDO."""
    node.counts = node.sdo[0x608F][1].raw / node.sdo[0x608F][2].raw
    node.gear = node.sdo[0x6091][1].raw / node.sdo[0x6091][2].raw
    node.rated = node.sdo[0x6076].raw * 1e-3


def check_holding(nodes):
    for node in nodes:
        err = (node.tpdo[1]["Position actual value"].raw - node.q0) * 2 * math.pi / (node.counts * node.gear)
        check(f"node {node.id} TPDO3 0x6061 = CSP", node.tpdo[3]["Modes of operation display"].raw == 8)
        check(f"node {node.id} OPERATION ENABLED", node.state == "OPERATION ENABLED", node.state)
        check(f"node {node.id} holds the pose against gravity (< 1 mrad)", abs(err) < 1e-3, f"{err} rad")


def check_emcy(nets, nodes, lockstep, hb_tasks, bus_of):
    emcys = {}
    for node in nodes:
        node.emcy.add_callback(lambda e, n=node.id: emcys.setdefault(n, e))
    hb_tasks[1].stop()  # bus B: the master's heartbeat stops
    on_b = [n for n in range(1, 7) if bus_of[n] == 1]
    end = time.monotonic() + 3
    while not all(n in emcys for n in on_b) and time.monotonic() < end:
        time.sleep(0.02)
    for n in on_b:
        e = emcys.get(n)
        check(f"node {n} EMCY 0x8130 after the master's heartbeat stopped", e is not None and e.code == 0x8130,
              str(e))
        if e:
            check(f"node {n} EMCY error register communication bit", e.register & 0x11 == 0x11, hex(e.register))
    for n in (n for n in range(1, 7) if n not in on_b):
        check(f"node {n} no EMCY (its master heartbeat continues)", n not in emcys, str(emcys.get(n)))


def configure(nodes, nets, bus, bus_of, eds_name):
    """Phases 2-4: SDO checks, remapping, mode, master heartbeat consumer, NMT start."""
    for node in nodes:
        check_sdo(node, bus, eds_name)
        remap(node)
        read_scaling(node)
        node.sdo[0x6060].raw = 8
        node.sdo[0x1016][1].raw = (127 << 16) | 100
    hb_tasks = [net.bus.send_periodic(can.Message(arbitration_id=0x77F, data=[5], is_extended_id=False), 0.02)
                for net in nets]
    for net in nets:
        net.nmt.send_command(0x01)  # start all
    for node in nodes:
        node.setup_402_state_machine(read_pdos=False)
        # python-can's udp_multicast hands the sender its own datagrams: subscribed to its
        # own RPDOs, python-canopen would time them, take them for periodic and stop sending
        # the control word (PdoMap.is_periodic); a master does not listen to its RPDOs
        for r in node.rpdo.map.values():
            if r.enabled:
                nets[bus_of[node.id]].unsubscribe(r.cob_id, r.on_message)
    return hb_tasks


def enable_and_hold(nodes, lock, cycles):
    """Phase 5: targets = the positions now, OPERATION ENABLED, `cycles` SYNCs of holding."""
    for _ in range(3):
        lock.cycle()
    for node in nodes:
        pos = node.tpdo[1]["Position actual value"].raw
        node.rpdo[1]["Target position"].raw = pos
        node.rpdo[1]["Torque offset"].raw = 0
        node.q0 = pos
    lock.start()
    for node in nodes:
        node.state = "OPERATION ENABLED"
    while lock.cycles < cycles:
        time.sleep(0.05)
    lock.halt()


def layout(bus):
    bus_of, positions = {}, {}
    for k, b in enumerate(bus["buses"]):
        for pos, n in enumerate(b["nodes"], 1):
            bus_of[n], positions[n] = k, pos
    return bus_of, positions


def main():
    ap = argparse.ArgumentParser()
    for k in ("plant", "eds", "bus-file", "model", "drives"):
        ap.add_argument("--" + k, required=True)
    ap.add_argument("--port", type=int, required=True)
    a = ap.parse_args()
    with open(a.bus_file) as f:
        bus = yaml.safe_load(f)
    bus_of, positions = layout(bus)
    a.buses = len(bus["buses"])
    eds_name = canopen.import_od(a.eds, 1)[0x1008].default
    truth = os.path.join(tempfile.mkdtemp(), "truth.txt")
    nets = []
    for k in range(a.buses):
        net = canopen.Network()
        net.connect(interface="udp_multicast", channel=GROUP, port=a.port + k, hop_limit=0)
        nets.append(net)
    plant = start_plant(a, truth)
    try:
        boot_all(nets, bus_of)
        nodes = [BaseNode402(n, a.eds) for n in range(1, 7)]
        for node in nodes:
            nets[bus_of[node.id]].add_node(node)
        hb_tasks = configure(nodes, nets, bus, bus_of, eds_name)
        lock = Lockstep(nets)
        enable_and_hold(nodes, lock, 1500)
        check_holding(nodes)
        check_tpdo2_phase(lock.sync_log[-48:], bus, positions)
        lock.start()
        check_emcy(nets, nodes, lock, hb_tasks, bus_of)
        lock.halt()
        plant.terminate()
        plant.wait(10)  # the truth file is complete once the plant has closed it
        check_truth(nodes, truth)
    finally:
        if plant.poll() is None:
            plant.kill()
        for net in nets:
            net.disconnect()
    print(f"plant_canopen_interop: {results['passed']} checks passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
