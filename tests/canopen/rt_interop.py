#!/usr/bin/env python3
"""irb140-rt --bus-file as CiA 301 / CiA 402 master of six python-canopen slaves.

Six python-canopen LocalNodes (the SDO server and the dictionary are python-canopen's), each
with a CiA 402 drive's dictionary built here (not from the project's EDS), on two python-can
udp_multicast buses. The PDOs, the NMT slave, the heartbeat and the CiA 402 state machine of
the slaves are written here from CiA 301 / CiA 402, independently of the library: each slave
answers a SYNC with the TPDOs its own dictionary says are due (transmission type, sync
start), and each bus ends its answer with a TIME frame (lockstep). Heartbeats go every 0x1017
ms of simulated time (SYNCs x 0x1006).

Scenarios: normal (also --mode CSP / CSV), emcy, heartbeat, no_heartbeat (node 6 never sends
one: quick stop at the first cycle past heartbeat_timeout_ms after NMT start), error_passive and bus_off (an
error frame on bus B in its answer to SYNC 120: quick stop from that cycle on), and two boots that must fail
(bad_identity: a product code 0x141; sdo_abort: 6060h read-only), each refused with node,
object and expected value named, before any SYNC.

Checks, against the bus file (read with PyYAML) and CiA 301 / CiA 402:
  * every object the master wrote is in the slave's dictionary with the bus file's value, and
    the writes came in CiA 301 order (each PDO invalid, mapping cleared, entries, count,
    transmission type, sync start, valid) as listed in expected_writes();
  * the SYNC counter runs 1..counter_overflow (0x1019) on both buses;
  * every RPDO's target torque is the executive's logged tau_cmd of that cycle in per-mille of
    0x6076 x gear ratio (its LCM log, controller_state_t), the control word brings every drive
    to OPERATION ENABLED;
  * scenario emcy: node 3 sends EMCY 0x2310 in its answer to SYNC E: every RPDO from that
    cycle on is the quick-stop control word 0x0002, none before;
  * scenario heartbeat: node 5 stops its heartbeat after SYNC H: the quick stop starts at the
    first cycle whose simulated time is more than heartbeat_timeout_ms after H's.
Exit status 0 when every check passed; the last line counts them.
"""
import argparse
import math
import os
import struct
import subprocess
import sys
import tempfile
import threading

import can
import canopen
import yaml
from canopen.objectdictionary import ODArray, ODRecord, ODVariable, ObjectDictionary, datatypes as dt

GROUP = "239.255.40.1"
Q0 = [0.1, -0.2, 0.3, 0.05, 0.5, -0.1]  # rad: where the slaves' joints stand
ENC_INC, ENC_REV, GEAR_MOTOR, GEAR_SHAFT, RATED_TORQUE = 4096, 1, 100, 1, 2000  # 0x608F, 0x6091, 0x6076 (mN·m)
EMCY_SYNC, EMCY_NODE, EMCY_CODE = 150, 3, 0x2310
HB_STOP_NODE = 5
SILENT_NODE = 6  # scenario no_heartbeat: never sends a heartbeat
BAD_ID_NODE, ABORT_NODE = 4, 2
# error frames (linux/can/error.h classes): CRTL 0x004 with data[1] TX_PASSIVE 0x20, BUSOFF 0x040
ERROR_BUS, ERROR_SYNC = "B", 120
ERROR_FRAMES = {"error_passive": (0x004, bytes([0, 0x20, 0, 0, 0, 0, 128, 0])),
                "bus_off": (0x040, bytes(8))}
# scenarios whose boot must fail, and the reason the executive must give (node, object, expected)
BOOT_FAILURES = {
    "bad_identity": f"node {BAD_ID_NODE}: 1018h.2 (product code) is 0x141, expected 0x140 (bus file)",
    "sdo_abort": f"node {ABORT_NODE}: SDO download 6060h.0: abort 0x06010002 (",
}
results = {"passed": 0, "failed": 0}


def check(what, ok, detail=""):
    if ok:
        results["passed"] += 1
    else:
        results["failed"] += 1
        print(f"FAIL {what}{': ' + detail if detail else ''}")


# ---- the CiA 402 dictionary, built here ---------------------------------------------------

def var(index, sub, name, dtype, default, access="rw", parent=None):
    v = ODVariable(name, index, sub)
    v.data_type, v.access_type, v.default = dtype, access, default
    if parent is not None:
        parent.add_member(v)
    return v


def record(od, index, name, members, kind=ODRecord, count_access="ro"):
    r = kind(name, index)
    var(index, 0, "Highest sub-index supported", dt.UNSIGNED8, len(members), count_access, r)
    for sub, (mname, dtype, default) in enumerate(members, start=1):
        var(index, sub, mname, dtype, default, "rw", r)
    od.add_object(r)


def drive_dictionary(node, scenario):
    od = ObjectDictionary()
    mode_access = "ro" if scenario == "sdo_abort" and node == ABORT_NODE else "rw"
    product = 0x141 if scenario == "bad_identity" and node == BAD_ID_NODE else 0x140
    for index, name, dtype, default, access in [
            (0x1000, "Device type", dt.UNSIGNED32, 0x00020192, "ro"),
            (0x1006, "Communication cycle period", dt.UNSIGNED32, 0, "rw"),
            (0x1017, "Producer heartbeat time", dt.UNSIGNED16, 0, "rw"),
            (0x1019, "Synchronous counter overflow value", dt.UNSIGNED8, 0, "rw"),
            (0x6007, "Abort connection option code", dt.INTEGER16, 1, "rw"),
            (0x6040, "Controlword", dt.UNSIGNED16, 0, "rw"),
            (0x6041, "Statusword", dt.UNSIGNED16, 0x0040, "ro"),
            (0x605A, "Quick stop option code", dt.INTEGER16, 2, "rw"),
            (0x605E, "Fault reaction option code", dt.INTEGER16, 2, "rw"),
            (0x6060, "Modes of operation", dt.INTEGER8, 0, mode_access),
            (0x6064, "Position actual value", dt.INTEGER32, 0, "ro"),
            (0x6065, "Following error window", dt.UNSIGNED32, 0, "rw"),
            (0x6066, "Following error time out", dt.UNSIGNED16, 0, "rw"),
            (0x606C, "Velocity actual value", dt.INTEGER32, 0, "ro"),
            (0x6071, "Target torque", dt.INTEGER16, 0, "rw"),
            (0x6076, "Motor rated torque", dt.UNSIGNED32, RATED_TORQUE, "rw"),
            (0x6077, "Torque actual value", dt.INTEGER16, 0, "ro"),
            (0x607A, "Target position", dt.INTEGER32, 0, "rw"),
            (0x60B2, "Torque offset", dt.INTEGER16, 0, "rw"),
            (0x60FF, "Target velocity", dt.INTEGER32, 0, "rw")]:
        od.add_object(var(index, 0, name, dtype, default, access))
    record(od, 0x1016, "Consumer heartbeat time", [("Consumer heartbeat time 1", dt.UNSIGNED32, 0)], ODArray)
    record(od, 0x1018, "Identity", [("Vendor-ID", dt.UNSIGNED32, 0), ("Product code", dt.UNSIGNED32, product),
                                    ("Revision number", dt.UNSIGNED32, 0x00010003),
                                    ("Serial number", dt.UNSIGNED32, node)])
    record(od, 0x608F, "Position encoder resolution", [("Encoder increments", dt.UNSIGNED32, ENC_INC),
                                                       ("Motor revolutions", dt.UNSIGNED32, ENC_REV)], ODArray)
    record(od, 0x6091, "Gear ratio", [("Motor revolutions", dt.UNSIGNED32, GEAR_MOTOR),
                                      ("Shaft revolutions", dt.UNSIGNED32, GEAR_SHAFT)], ODArray)
    record(od, 0x60C2, "Interpolation time period", [("Interpolation time period value", dt.UNSIGNED8, 1),
                                                     ("Interpolation time index", dt.INTEGER8, -3)])
    for k in range(4):
        record(od, 0x1400 + k, f"RPDO{k + 1} communication parameter",
               [("COB-ID", dt.UNSIGNED32, 0x80000000 | (0x200 + 0x100 * k + node)),
                ("Transmission type", dt.UNSIGNED8, 255)])
        record(od, 0x1800 + k, f"TPDO{k + 1} communication parameter",
               [("COB-ID", dt.UNSIGNED32, 0x80000000 | (0x180 + 0x100 * k + node)),
                ("Transmission type", dt.UNSIGNED8, 255), ("Inhibit time", dt.UNSIGNED16, 0),
                ("Reserved", dt.UNSIGNED8, 0), ("Event timer", dt.UNSIGNED16, 0),
                ("SYNC start value", dt.UNSIGNED8, 0)])
        for base in (0x1600, 0x1A00):
            record(od, base + k, f"PDO mapping {base + k:04X}",
                   [(f"Mapping entry {i}", dt.UNSIGNED32, 0) for i in range(1, 9)], ODRecord, "rw")
    return od


# ---- a slave: NMT, heartbeat, CiA 402 state machine, PDOs ---------------------------------

SOD, RTSO, SO, OE, QSA, FAULT = 0x0040, 0x0021, 0x0023, 0x0027, 0x0007, 0x0008


def next_state(state, cw):
    """CiA 402 figure 4 / table 5 for the commands a master sends."""
    if state == FAULT:
        return SOD if cw & 0x80 else FAULT
    if cw & 0x02 == 0:                      # disable voltage
        return SOD
    if cw & 0x06 == 0x02:                   # quick stop
        return QSA if state in (OE, QSA) else SOD
    if cw & 0x0F == 0x06:                   # shutdown
        return RTSO if state in (SOD, RTSO, SO, OE) else state
    if cw & 0x0F == 0x07:                   # switch on / disable operation
        return SO if state in (RTSO, SO, OE) else state
    if cw & 0x0F == 0x0F:                   # enable operation
        return OE if state in (SO, OE, QSA) else (SO if state == RTSO else state)
    return state


class Slave:
    def __init__(self, node, position, network, scenario):
        self.id, self.position, self.net = node, position, network
        self.local = canopen.LocalNode(node, drive_dictionary(node, scenario))
        self.local._write_callbacks.remove(self.local.nmt.on_write)  # heartbeats in simulated time, below
        self.writes = []
        self.local.add_write_callback(self.on_write)
        network.add_node(self.local)
        network.subscribe(0x000, self.on_nmt)
        network.subscribe(0x200 + node, self.on_rpdo)
        self.nmt = 0
        self.state = SOD
        self.enabled_at = None    # the SYNC count when it reached OPERATION ENABLED
        self.syncs = 0            # SYNCs seen in OPERATIONAL
        self.last_hb_sync = None  # the SYNC count of the last heartbeat
        self.hb_stopped = False
        self.silent = scenario == "no_heartbeat" and node == SILENT_NODE
        self.rpdos = []           # (SYNC count, control word, target torque 6071h or torque offset 60B2h)
        self.targets = []         # (SYNC count, control word, 607Ah, 60FFh)
        self.torque_permille = 0
        self.sent = {}            # SYNC count -> {TPDO number: {object: value}}
        self.tpdo_started, self.tpdo_count = {}, {}
        self.increments = round(Q0[node - 1] * ENC_INC * GEAR_MOTOR / (2 * math.pi * ENC_REV * GEAR_SHAFT))

    def on_write(self, index, subindex, od, data, **_):
        self.writes.append((index, subindex, int.from_bytes(data, "little")))

    def u(self, index, sub):
        return int.from_bytes(self.local.get_data(index, sub), "little")

    def heartbeat(self, sync_count):
        self.net.send_message(0x700 + self.id, [self.nmt])
        self.last_hb_sync = sync_count

    def on_nmt(self, can_id, data, timestamp):
        cs, node = data[0], data[1]
        if node not in (0, self.id):
            return
        if cs in (0x81, 0x82):  # reset node / communication: back to the defaults, boot-up
            for index in [i for i in self.local.data_store if cs == 0x81 or i < 0x2000]:
                del self.local.data_store[index]
            self.nmt = 0
            self.net.send_message(0x700 + self.id, [0])
            self.nmt = 0x7F
        elif cs == 0x01:
            self.nmt = 0x05
            if not self.silent:
                self.heartbeat(0)
        elif cs == 0x80:
            self.nmt = 0x7F
        elif cs == 0x02:
            self.nmt = 0x04

    def mapping(self, base):
        return [self.u(base, i) for i in range(1, self.u(base, 0) + 1)]

    def on_rpdo(self, can_id, data, timestamp):
        if self.nmt != 0x05 or self.u(0x1400, 1) & 0x80000000:
            return
        values, offset = {}, 0
        for entry in self.mapping(0x1600):
            index, bits = entry >> 16, entry & 0xFF
            raw = int.from_bytes(data[offset // 8:(offset + bits) // 8], "little")
            if index in (0x6071, 0x60B2, 0x607A, 0x60FF) and raw >= 1 << (bits - 1):
                raw -= 1 << bits
            values[index] = raw
            offset += bits
        cw = values.get(0x6040, 0)
        self.state = next_state(self.state, cw)
        if self.state == OE and self.enabled_at is None:
            self.enabled_at = self.syncs
        self.rpdos.append((self.syncs, cw, values.get(0x6071, values.get(0x60B2))))
        self.torque_permille = values.get(0x6071, values.get(0x60B2, 0))
        self.targets.append((self.syncs, cw, values.get(0x607A), values.get(0x60FF)))

    def value_of(self, index):
        """The feedback: a fixed position, a velocity that changes every SYNC (so that each TPDO2
        is told apart), the torque actual = the last target torque (an ideal torque loop)."""
        return {0x6041: self.state | 0x0200, 0x6064: self.increments, 0x606C: self.velocity(),
                0x6077: self.torque_permille}.get(index, 0)

    def velocity(self):
        return 100 * self.syncs * (1 if self.id % 2 else -1)

    def tpdo(self, k):
        entries, payload = self.mapping(0x1A00 + k), b""
        self.sent.setdefault(self.syncs, {})[k + 1] = {e >> 16: self.value_of(e >> 16) for e in entries}
        for entry in entries:
            index, bits = entry >> 16, entry & 0xFF
            payload += (self.value_of(index) & ((1 << bits) - 1)).to_bytes(bits // 8, "little")
        self.net.send_message(self.u(0x1800 + k, 1) & 0x7FF, payload)

    def due(self, k, counter):
        """CiA 301 7.5.2.35: type n every n-th SYNC; a sync start value: the first at that counter."""
        n, start = self.u(0x1800 + k, 2), self.u(0x1800 + k, 6)
        if not 1 <= n <= 240:
            return False
        if not self.tpdo_started.get(k):
            if start and counter != start:
                return False
            self.tpdo_started[k], self.tpdo_count[k] = True, 0
            if start:
                return True
        self.tpdo_count[k] += 1
        return self.tpdo_count[k] % n == 0

    def on_sync(self, counter, scenario):
        if self.nmt != 0x05:
            return
        self.syncs += 1
        for k in range(4):
            if not self.u(0x1800 + k, 1) & 0x80000000 and self.due(k, counter):
                self.tpdo(k)
        if scenario == "emcy" and self.id == EMCY_NODE and self.syncs == EMCY_SYNC:
            self.net.send_message(0x80 + self.id, struct.pack("<HB5s", EMCY_CODE, 0x02, b"\0" * 5))
        hb_syncs = self.u(0x1017, 0) * 1000 // max(1, self.u(0x1006, 0))
        if scenario == "heartbeat" and self.id == HB_STOP_NODE and self.syncs > 100:
            self.hb_stopped = True
        if hb_syncs and self.syncs % hb_syncs == 0 and not self.hb_stopped and not self.silent:
            self.heartbeat(self.syncs)


class Segment:
    """One bus: its slaves answer each SYNC, then TIME (the answer's end in lockstep)."""

    def __init__(self, port, nodes, scenario, name):
        self.name = name
        self.bus = can.Bus(interface="udp_multicast", channel=GROUP, port=port, hop_limit=0)
        self.net = canopen.Network(self.bus)
        self.net.connect()
        self.scenario = scenario
        self.slaves = [Slave(n, p, self.net, scenario) for p, n in enumerate(nodes, start=1)]
        self.counters, self.lock = [], threading.Lock()
        self.net.subscribe(0x080, self.on_sync)
        self.master_heartbeats = []  # the SYNC count when the master's heartbeat came
        self.net.subscribe(0x77F, lambda can_id, data, t: self.master_heartbeats.append((len(self.counters), bytes(data))))

    def on_sync(self, can_id, data, timestamp):
        counter = data[0] if data else 0
        self.counters.append(counter)
        for s in self.slaves:
            s.on_sync(counter, self.scenario)
        if self.scenario in ERROR_FRAMES and self.name == ERROR_BUS and len(self.counters) == ERROR_SYNC:
            classes, data = ERROR_FRAMES[self.scenario]
            self.bus.send(can.Message(arbitration_id=classes, data=data, is_error_frame=True, is_extended_id=False))
        period_us = self.slaves[0].u(0x1006, 0)
        ms = len(self.counters) * period_us // 1000
        self.net.send_message(0x100, struct.pack("<IH", ms % 86400000, ms // 86400000))

    def close(self):
        self.net.disconnect()


# ---- what the master must have done ---------------------------------------------------------

def pdo_writes(comm, cob, transmission, entries, sync_start=None):
    mp = comm + 0x200
    w = [(comm, 1, 0x80000000 | cob), (mp, 0, 0)]
    w += [(mp, i, e) for i, e in enumerate(entries, start=1)]
    w += [(mp, 0, len(entries)), (comm, 2, transmission)]
    if sync_start is not None:
        w.append((comm, 6, sync_start))
    return w + [(comm, 1, cob)]


def map_value(text):
    index, sub, bits = text.split(":")
    return int(index, 16) << 16 | int(sub) << 8 | int(bits)


def expected_writes(cfg, node, position, rate_hz):
    d, m = cfg["drives"], cfg["master"]
    period_us = round(1e6 / rate_hz)
    mode = {"CST": 10, "CSP": 8, "CSV": 9}[d["mode"]]
    ip = (period_us // 1000, 0xFD) if period_us % 1000 == 0 else (period_us, 0xFA)
    w = [(0x1006, 0, 0), (0x1019, 0, cfg["sync"]["counter_overflow"]), (0x1006, 0, period_us),
         (0x1017, 0, d["heartbeat_ms"]), (0x1016, 1, m["node_id"] << 16 | d["master_timeout_ms"]),
         (0x6007, 0, d["abort_connection_option"] & 0xFFFF), (0x605A, 0, d["quick_stop_option"] & 0xFFFF),
         (0x605E, 0, d["fault_reaction_option"] & 0xFFFF), (0x6065, 0, d["following_error_window"]),
         (0x6066, 0, d["following_error_timeout_ms"]), (0x6060, 0, mode), (0x60C2, 1, ip[0]), (0x60C2, 2, ip[1])]
    for k, p in enumerate(d["rpdo"][d["mode"]]):
        w += pdo_writes(0x1400 + k, p["cob"] + node, p["transmission"], [map_value(e) for e in p["map"]])
    for k, p in enumerate(d["tpdo"]):
        start = position if p.get("sync_start") == "position" else 0
        w += pdo_writes(0x1800 + k, p["cob"] + node, p["transmission"], [map_value(e) for e in p["map"]], start)
    return w


def read_lcm_log(path, types_dir, channel_wanted="IRB140_CONTROLLER_STATE"):
    """controller_state_t (or joint_state_t) by cycle from an LCM log (the log's event format,
    decoded by lcm-gen's type)."""
    sys.path.insert(0, types_dir)
    from irb140_msg import controller_state_t, joint_state_t
    kind = controller_state_t if channel_wanted == "IRB140_CONTROLLER_STATE" else joint_state_t
    out, data = {}, open(path, "rb").read()
    pos = 0
    while pos + 28 <= len(data):
        sync, _, _, clen, dlen = struct.unpack_from(">IqqII", data, pos)
        if sync != 0xEDA1DA01:
            break
        channel = data[pos + 28:pos + 28 + clen].decode()
        body = data[pos + 28 + clen:pos + 28 + clen + dlen]
        pos += 28 + clen + dlen
        if channel == channel_wanted:
            msg = kind.decode(body)
            out[msg.cycle] = msg
    return out


def round_half_away(x):
    return int(math.copysign(math.floor(abs(x) + 0.5), x))


def check_targets(mode, s, log):
    """CSP: 607Ah = the reference position of the next SYNC (the q_des of the cycle that SYNC
    starts) in increments; CSV: 60FFh = q̇_des of the cycle that sent it (operating)."""
    inc_per_rad = ENC_INC * GEAR_MOTOR / (2 * math.pi * ENC_REV * GEAR_SHAFT)
    operating = [(k, p, v) for k, cw, p, v in s.targets if cw == 0x000F and k - 1 in log]
    if mode == "CSP":
        operating = [(k, p, v) for k, p, v in operating if k in log]
        wrong = [(k, p) for k, p, v in operating if p != round_half_away(log[k].q_des[s.id - 1] * inc_per_rad)]
    else:
        wrong = [(k, v) for k, p, v in operating if v != round_half_away(log[k - 1].qd_des[s.id - 1] * inc_per_rad)]
    check(f"node {s.id}: {mode} targets = logged reference in increments", operating and not wrong,
          f"{len(operating)} operating RPDOs, wrong {wrong[:5]}")


def check_feedback(cfg, s, joints):
    """The executive's logged joint state against what the slave sent: q from 6064h, τ from
    6077h (per SYNC, TPDO1), q̇ from 606Ch of the last TPDO2, which must come at the SYNCs its
    transmission type and sync start give (every N-th from the position p on the bus, or 1)."""
    rad_per_inc = 2 * math.pi * ENC_REV / ENC_INC / (GEAR_MOTOR / GEAR_SHAFT)
    nm_per_permille = RATED_TORQUE * 1e-6 * GEAR_MOTOR / GEAR_SHAFT
    tpdo2 = sorted(k for k, t in s.sent.items() if 2 in t)
    every = cfg["drives"]["tpdo"][1]["transmission"]
    first = s.position if cfg["drives"]["tpdo"][1].get("sync_start") == "position" else 1
    check(f"node {s.id}: TPDO2 at SYNC {first}, {first + every}, ...",
          tpdo2 and tpdo2 == list(range(first, tpdo2[-1] + 1, every)), f"{tpdo2[:6]}")
    close = lambda a, b: abs(a - b) <= 1e-12 * max(1.0, abs(b))
    wrong, velocity = [], 0
    for k in sorted(s.sent):
        if 2 in s.sent[k]:
            velocity = s.sent[k][2][0x606C]
        j = joints.get(k - 1)
        if j is None or 1 not in s.sent[k]:
            continue
        i = s.id - 1
        want = (s.sent[k][1][0x6064] * rad_per_inc, velocity * rad_per_inc, s.sent[k][1][0x6077] * nm_per_permille)
        if not (close(j.q[i], want[0]) and close(j.qd[i], want[1]) and close(j.torque[i], want[2])):
            wrong.append((k, (j.q[i], j.qd[i], j.torque[i]), want))
    check(f"node {s.id}: logged q, q̇, τ = 6064h, 606Ch, 6077h scaled (every cycle)", not wrong and len(joints) > 0,
          f"{wrong[:3]}")


def check_run(cfg, segments, log, rate_hz, scenario, joints):
    slaves = {s.id: s for seg in segments for s in seg.slaves}
    for seg in segments:
        for s in seg.slaves:
            want = expected_writes(cfg, s.id, s.position, rate_hz)
            check(f"node {s.id}: downloads in CiA 301 order", s.writes == want,
                  f"got {[(hex(i), j, hex(v)) for i, j, v in s.writes[:len(want) + 2]]}")
            final = {}
            for index, sub, value in want:
                final[(index, sub)] = value
            bad = [(hex(i), j) for (i, j), v in final.items() if s.u(i, j) != v]
            check(f"node {s.id}: configuration in its dictionary", not bad, f"differs at {bad}")
        every = round(cfg["master"]["heartbeat_ms"] * rate_hz / 1000)
        hb = seg.master_heartbeats
        check(f"bus {seg.name}: master heartbeat 0x77F = 05h every {every} SYNCs ({cfg['master']['heartbeat_ms']} ms)",
              len(hb) > 3 and all(d == b"\x05" for _, d in hb) and
              all(b[0] - a[0] == every for a, b in zip(hb, hb[1:])), f"{hb[:6]}")
        n = cfg["sync"]["counter_overflow"]
        check(f"bus {seg.slaves[0].id}..: SYNC counter 1..{n}", len(seg.counters) > 2 * n and
              all(c == i % n + 1 for i, c in enumerate(seg.counters)), f"{seg.counters[:30]}")
    nm_per_permille = RATED_TORQUE * 1e-6 * GEAR_MOTOR / GEAR_SHAFT
    fault_sync = None
    if scenario == "emcy":
        fault_sync = EMCY_SYNC
    elif scenario in ERROR_FRAMES:
        fault_sync = ERROR_SYNC
    elif scenario == "no_heartbeat":  # the first cycle more than the consumer time after NMT start
        period_ms = 1000.0 / rate_hz
        fault_sync = next(k for k in range(1, 100000) if k * period_ms > cfg["master"]["heartbeat_timeout_ms"])
    elif scenario == "heartbeat":
        last = slaves[HB_STOP_NODE].last_hb_sync
        timeout_ms = cfg["master"]["heartbeat_timeout_ms"]
        period_ms = 1000.0 / rate_hz
        fault_sync = next(k for k in range(last, last + 100000) if (k - last) * period_ms > timeout_ms)
    for s in slaves.values():
        matched = [r for r in s.rpdos if r[0] - 1 in log]
        check(f"node {s.id}: every RPDO has its cycle in the log", len(matched) == len(s.rpdos) and s.rpdos,
              f"{len(matched)} of {len(s.rpdos)}")
        wrong = [(k, t, log[k - 1].tau_cmd[s.id - 1]) for k, cw, t in matched
                 if t != round_half_away(log[k - 1].tau_cmd[s.id - 1] / nm_per_permille)]
        check(f"node {s.id}: RPDO target torque = logged tau_cmd in per-mille", not wrong, f"{wrong[:5]}")
        check_feedback(cfg, s, joints)
        if cfg["drives"]["mode"] in ("CSP", "CSV"):
            check_targets(cfg["drives"]["mode"], s, log)
        if fault_sync is None:
            check(f"node {s.id}: reached OPERATION ENABLED", s.enabled_at is not None, f"state 0x{s.state:04X}")
            check(f"node {s.id}: no quick stop", all(cw != 0x0002 for _, cw, _ in s.rpdos))
        else:
            first = next((k for k, cw, _ in s.rpdos if cw == 0x0002), None)
            check(f"node {s.id}: quick stop from SYNC {fault_sync} on ({scenario})", first == fault_sync and
                  all(cw == 0x0002 for k, cw, _ in s.rpdos if k >= fault_sync), f"first quick stop at SYNC {first}")
            check(f"node {s.id}: operating before", any(cw == 0x000F for k, cw, _ in s.rpdos if k < fault_sync))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rt", required=True)
    ap.add_argument("--bus-file", required=True)
    ap.add_argument("--ports", required=True, help="P: the bus file's buses on ports P, P + 1, ...")
    ap.add_argument("--lcm-port", required=True)
    ap.add_argument("--types", required=True, help="lcm-gen Python types")
    ap.add_argument("--scenario", choices=["normal", "emcy", "heartbeat", "no_heartbeat", "error_passive", "bus_off",
                                           "bad_identity", "sdo_abort"],
                    default="normal")
    ap.add_argument("--mode", choices=["CST", "CSP", "CSV"], help="irb140-rt --mode (default: the bus file's)")
    ap.add_argument("--rate", type=float, default=500)
    ap.add_argument("--cycles", type=int, default=400)
    ap.add_argument("--realtime", action="store_true",
                    help="by hand only: without --lockstep (timing-dependent: no ctest runs it)")
    ap.add_argument("--alloc-check", action="store_true",
                    help="--rt is irb140-rt-alloccheck: its loop thread must make no allocator call")
    a = ap.parse_args()
    cfg = yaml.safe_load(open(a.bus_file))
    ports = [int(a.ports) + k for k in range(len(cfg["buses"]))]
    segments = [Segment(port, bus["nodes"], a.scenario, bus["name"]) for port, bus in zip(ports, cfg["buses"])]
    with tempfile.TemporaryDirectory() as tmp:
        log_path = os.path.join(tmp, "run.lcm")
        argv = [a.rt, "--bus-file", a.bus_file, "--bus", ",".join(f"udp://{GROUP}:{p}" for p in ports),
                "--rate", str(a.rate), "--lockstep", "--lockstep-guard", "2000", "--activate",
                "--duration", str(a.cycles / a.rate), "--priority", "0", "-q",
                "--lcm", f"udpm://239.255.76.67:{a.lcm_port}?ttl=0", "--log", log_path]
        if a.realtime:
            argv = [x for x in argv if x not in ("--lockstep",)] + ["--missing-limit", "100"]
        if a.mode:
            argv += ["--mode", a.mode]
            cfg["drives"]["mode"] = a.mode
        print(" ".join(argv))
        run = subprocess.run(argv, capture_output=True, text=True, timeout=300)
        print(run.stdout[-3000:], run.stderr[-3000:])
        for seg in segments:
            seg.close()
        if a.scenario in BOOT_FAILURES:
            check("irb140-rt refused to start", run.returncode == 1, f"exit status {run.returncode}")
            check(f"the reason: {BOOT_FAILURES[a.scenario]}", BOOT_FAILURES[a.scenario] in run.stderr)
            check("no SYNC was sent", all(not seg.counters for seg in segments))
            print(f"{results['passed']} checks passed, {results['failed']} failed")
            return 1 if results["failed"] else 0
        check("irb140-rt ran to the end", run.returncode in ((0,) if a.scenario == "normal" else (0, 3)),
              f"exit status {run.returncode}")
        if a.alloc_check:
            check("no allocator call on the loop thread after its start",
                  "loop thread allocator calls after start: 0\n" in run.stdout)
        if a.scenario != "normal":
            who = {"emcy": f"node {EMCY_NODE}: EMCY 0x{EMCY_CODE:04X}", "heartbeat": f"node {HB_STOP_NODE} heartbeat lost",
                   "error_passive": f"bus {ERROR_BUS}: CAN error-passive (tx errors 128", "bus_off": f"bus {ERROR_BUS}: CAN bus-off",
                   "no_heartbeat": f"node {SILENT_NODE}: no heartbeat within"}[a.scenario]
            check(f"the fault names {who}", who in run.stdout + run.stderr)
        log = read_lcm_log(log_path, a.types) if os.path.exists(log_path) else {}
        check("the LCM log has the cycles", len(log) >= a.cycles // 2, f"{len(log)} cycles")
        joints = read_lcm_log(log_path, a.types, "IRB140_JOINT_STATE") if os.path.exists(log_path) else {}
        check_run(cfg, segments, log, a.rate, a.scenario, joints)
        if a.scenario == "normal":
            for name in ("feedback frames lost 0,", "feedback duplicates 0,", "lockstep timeouts 0"):
                check(f"executive summary: {name.strip(',')}", a.realtime or name in run.stdout)
    print(f"{results['passed']} checks passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
