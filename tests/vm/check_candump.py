#!/usr/bin/env python3
"""Check a candump -l log of the CiA 301/402 network of a bus file run over SocketCAN (tests/vm).

Every expectation comes from the bus file (read with PyYAML) and CiA 301 / CiA 402; every frame
but the SDOs is decoded with the DBC irb140-dbc-gen made of the same file (cantools), at the
DBC's length. SDO frames (0x600+n / 0x580+n, not in the DBC) are decoded here per CiA 301
(expedited transfers: byte 0 the command, 1-2 the index, 3 the subindex, 4-7 the data).

Per bus (the file's buses in order on the --bus interfaces), before the first SYNC:
  * NMT reset communication (0x000: 82 n) for every node of the bus, then its boot-up
    (0x700+n: 00), then SDO requests each answered once, at the same index and subindex,
    never aborted (0x80); the uploads of 1000h and 1018h.1-3 give the file's identity, the
    last download of every object the file sets (1006h, 1019h, 1017h, 1016h.1, 6007h, 605Ah,
    605Eh, 6065h, 6066h, 6060h, 60C2h, the PDOs' communication and mapping records) is the
    file's value; then NMT start (0x000: 01 n), after which no SDO;
From the first SYNC on:
  * SYNC counters 1..counter_overflow (0x1019) in turn, or empty SYNCs when it is 0;
  * after each SYNC every node's RPDOs of the mode once and its TPDOs due at that SYNC (CiA 301
    transmission type n: every n-th SYNC, from the sync start's counter when set) once, the
    RPDOs after the TPDOs; with --lockstep one TIME per SYNC, between them;
  * the master's (0x700+id) and the drives' heartbeats in OPERATIONAL (05), consecutive ones
    their period (master heartbeat_ms, 1017h) x the SYNC rate apart;
  * no EMCY with an error code, no NMT, no SDO; every drive in OPERATION ENABLED at some SYNC,
    no status word with the fault bit;
and with --cycles the SYNCs of every bus equal the executive's cycle count."""
import argparse
import collections
import re
import sys

import cantools
import yaml

LINE = re.compile(r"^\((\d+\.\d+)\) (\S+) ([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})(##[0-9A-Fa-f]|#)((?:[0-9A-Fa-f]{2})*)$")
# CiA 301 function codes and NMT
NMT, SYNC, TIME, EMCY, TSDO, RSDO, HEARTBEAT = 0x000, 0x080, 0x100, 0x080, 0x580, 0x600, 0x700
NMT_START, NMT_RESET_COMM = 0x01, 0x82
BOOTUP, OPERATIONAL, PRE_OPERATIONAL = 0x00, 0x05, 0x7F
SDO_ABORT = 0x80
MODES = {"CSP": 8, "CSV": 9, "CST": 10}  # CiA 402 6060h
STATUS_MASK, OPERATION_ENABLED, FAULT_BIT = 0x006F, 0x0027, 0x0008  # CiA 402 6041h


class Frame:
    def __init__(self, line_no, iface, fid, data):
        self.line, self.iface, self.id, self.data = line_no, iface, fid, data


def load_net(path, mode):
    """The network of a bus file: buses, nodes, SYNC, heartbeats, PDOs, the objects it sets."""
    with open(path) as f:
        y = yaml.safe_load(f)
    d = y["drives"]
    net = {
        "buses": [(b["name"], list(b["nodes"])) for b in y["buses"]],
        "master": int(y["master"]["node_id"]), "master_hb_ms": int(y["master"]["heartbeat_ms"]),
        "overflow": int(y["sync"]["counter_overflow"]), "period_us": int(y["sync"]["period_us"]),
        "hb_ms": int(d["heartbeat_ms"]), "mode": mode or d["mode"],
        "rpdo": d["rpdo"][mode or d["mode"]], "tpdo": d["tpdo"], "drives": d,
    }
    return net


def mapping(entry):
    index, sub, bits = entry.split(":")
    return (int(index, 16) << 16) | (int(sub, 16) << 8) | int(bits)


def pdo_objects(pdos, comm, node, is_tpdo):
    """The last value CiA 301 says a PDO's communication and mapping records are written to."""
    want = {}
    for k, p in enumerate(pdos):
        want[(comm + k, 1)] = int(p["cob"]) + node
        want[(comm + k, 2)] = int(p["transmission"])
        if is_tpdo:
            want[(comm + k, 6)] = int(p.get("sync_start", 0))
        want[(comm + 0x200 + k, 0)] = len(p["map"])
        for j, e in enumerate(p["map"], 1):
            want[(comm + 0x200 + k, j)] = mapping(e)
    return want


def expected_downloads(net, node):
    d = net["drives"]
    want = {(0x1006, 0): net["period_us"], (0x1019, 0): net["overflow"], (0x1017, 0): net["hb_ms"],
            (0x1016, 1): (net["master"] << 16) | int(d["master_timeout_ms"]),
            (0x6007, 0): int(d["abort_connection_option"]), (0x605A, 0): int(d["quick_stop_option"]),
            (0x605E, 0): int(d["fault_reaction_option"]), (0x6065, 0): int(d["following_error_window"]),
            (0x6066, 0): int(d["following_error_timeout_ms"]), (0x6060, 0): MODES[net["mode"]]}
    want.update(pdo_objects(net["rpdo"], 0x1400, node, False))
    want.update(pdo_objects(net["tpdo"], 0x1800, node, True))
    return want


def expected_uploads(net):
    d = net["drives"]
    return {(0x1000, 0): int(d["device_type"]), (0x1018, 1): int(d["vendor_id"]),
            (0x1018, 2): int(d["product_code"])}


def read_log(path, errors):
    frames = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            m = LINE.match(line.strip())
            if not m:
                errors.append(f"line {n}: not a candump log line: {line.strip()!r}")
            elif m.group(4) != "#":
                errors.append(f"line {n}: a CAN FD frame; the network is classical CAN")
            else:
                frames.append(Frame(n, m.group(2), int(m.group(3), 16), bytes.fromhex(m.group(5))))
    return frames


class Bus:
    """One bus's frames and what its checks found."""

    def __init__(self, name, iface, nodes):
        self.name, self.iface, self.nodes = name, iface, nodes
        self.frames, self.syncs, self.sdo_transfers, self.counts = [], 0, 0, collections.Counter()

    def err(self, errors, frame, text):
        where = f"line {frame.line}: " if frame is not None else ""
        errors.append(f"bus {self.name} ({self.iface}): {where}{text}")


def node_of(fid, base):
    return fid - base if base < fid <= base + 0x7F else None


def decode_dbc(db, net, bus, f, errors):
    """The frame's DBC message and signals, or None (an error said) when it is none of the bus's."""
    try:
        msg = db.get_message_by_frame_id(f.id)
    except KeyError:
        bus.err(errors, f, f"id 0x{f.id:03x} is not in the DBC")
        return None, None
    empty_sync = f.id == SYNC and net["overflow"] == 0
    if len(f.data) != (0 if empty_sync else msg.length):
        bus.err(errors, f, f"{msg.name}: {len(f.data)} bytes, expected {0 if empty_sync else msg.length}")
        return None, None
    node = int(msg.senders[0][5:]) if msg.senders and msg.senders[0].startswith("Drive") else None
    for r in msg.receivers:
        if r.startswith("Drive"):
            node = int(r[5:])
    if node is not None and node not in bus.nodes:
        bus.err(errors, f, f"{msg.name} of node {node}, which is not on this bus")
        return None, None
    bus.counts[msg.name] += 1
    return msg, ({} if empty_sync else msg.decode(f.data, decode_choices=False))


# ---- the boot: NMT, boot-ups, SDO ------------------------------------------------------------

def sdo_index(data):
    return (data[1] | (data[2] << 8), data[3])


def sdo_value(data):
    """An expedited transfer's value (CiA 301: n = bytes of 4 not holding data when s is set)."""
    size = 4 - ((data[0] >> 2) & 3) if data[0] & 0x01 else 4
    return int.from_bytes(data[4:4 + size], "little")


def check_sdo_pair(bus, node, req, rsp, errors, written, read):
    if len(req.data) != 8 or len(rsp.data) != 8:
        bus.err(errors, rsp, f"node {node}: SDO frames of {len(req.data)}/{len(rsp.data)} bytes, expected 8")
        return
    key = sdo_index(req.data)
    if rsp.data[0] == SDO_ABORT:
        bus.err(errors, rsp, f"node {node}: SDO abort 0x{sdo_value(rsp.data):08X} of {key[0]:04X}h.{key[1]}")
    elif sdo_index(rsp.data) != key:
        bus.err(errors, rsp, f"node {node}: SDO answer for {sdo_index(rsp.data)}, request {key}")
    elif req.data[0] >> 5 == 1 and rsp.data[0] == 0x60:  # expedited download, its confirmation
        written[key] = sdo_value(req.data)
    elif req.data[0] == 0x40 and rsp.data[0] >> 5 == 2 and rsp.data[0] & 0x02:  # expedited upload
        read[key] = sdo_value(rsp.data)
    else:
        bus.err(errors, rsp, f"node {node}: SDO request 0x{req.data[0]:02X} answered by 0x{rsp.data[0]:02X}")


def check_sdo_values(net, bus, node, written, read, errors):
    for key, want in expected_downloads(net, node).items():
        if written.get(key) != want:
            got = "never written" if key not in written else f"0x{written[key]:X}"
            bus.err(errors, None, f"node {node}: {key[0]:04X}h.{key[1]} {got}, the bus file gives 0x{want:X}")
    ip = (written.get((0x60C2, 1)), written.get((0x60C2, 2)))  # interpolation period: value · 10^index s
    if None in ip or abs(ip[0] * 10.0 ** (ip[1] - 256 if ip[1] > 127 else ip[1]) - net["period_us"] * 1e-6) > 1e-12:
        bus.err(errors, None, f"node {node}: 60C2h.1/.2 = {ip}, not the period {net['period_us']} us")
    for key, want in expected_uploads(net).items():
        if read.get(key) != want:
            bus.err(errors, None, f"node {node}: {key[0]:04X}h.{key[1]} read {read.get(key)}, the bus file gives 0x{want:X}")
    rev = read.get((0x1018, 3))
    if rev is None or rev >> 16 != int(net["drives"]["revision_major"]):
        bus.err(errors, None, f"node {node}: 1018h.3 read {rev}, major revision {net['drives']['revision_major']} wanted")


def boot_events(bus, boot, errors):
    """Where each node's reset, boot-up, SDOs and start are in the boot frames (indexes)."""
    ev = {n: {"reset": [], "bootup": [], "start": [], "sdo": []} for n in bus.nodes}
    for i, f in enumerate(boot):
        if f.id == NMT and len(f.data) == 2 and f.data[1] in ev:
            kind = {NMT_RESET_COMM: "reset", NMT_START: "start"}.get(f.data[0])
            if kind:
                ev[f.data[1]][kind].append(i)
            else:
                bus.err(errors, f, f"NMT command 0x{f.data[0]:02X} for node {f.data[1]}")
        elif f.id == NMT:
            bus.err(errors, f, f"NMT {f.data.hex()}: not a command for a node of this bus")
        elif node_of(f.id, HEARTBEAT) in ev and f.data == bytes([BOOTUP]):
            ev[node_of(f.id, HEARTBEAT)]["bootup"].append(i)
        elif node_of(f.id, RSDO) in ev or node_of(f.id, TSDO) in ev:
            ev[node_of(f.id, RSDO) or node_of(f.id, TSDO)]["sdo"].append(i)
    return ev


def check_boot_node(net, bus, node, boot, e, errors):
    if not e["reset"] or not e["start"]:
        bus.err(errors, None, f"node {node}: NMT reset communication {len(e['reset'])}, start {len(e['start'])} times")
        return
    reset, start = e["reset"][-1], e["start"][-1]
    if not any(reset < b for b in e["bootup"]):
        bus.err(errors, boot[reset], f"node {node}: no boot-up 0x{HEARTBEAT + node:03X} after NMT reset communication")
        return
    bootup = min(b for b in e["bootup"] if reset < b)
    sdo = [boot[i] for i in e["sdo"] if i > reset]
    if not sdo or boot.index(sdo[0]) < bootup or boot.index(sdo[-1]) > start:
        bus.err(errors, boot[start], f"node {node}: the SDOs are not between its boot-up and NMT start")
    written, read = {}, {}
    for k in range(0, len(sdo) - 1, 2):
        req, rsp = sdo[k], sdo[k + 1]
        if req.id != RSDO + node or rsp.id != TSDO + node:
            bus.err(errors, rsp, f"node {node}: SDO 0x{req.id:03X} then 0x{rsp.id:03X}, not a request and its answer")
            return
        check_sdo_pair(bus, node, req, rsp, errors, written, read)
    if len(sdo) % 2:
        bus.err(errors, sdo[-1], f"node {node}: an SDO request without an answer")
    check_sdo_values(net, bus, node, written, read, errors)
    bus.sdo_transfers += len(sdo) // 2


def check_boot(net, db, bus, boot, errors):
    ev = boot_events(bus, boot, errors)
    for f in boot:
        if node_of(f.id, RSDO) in bus.nodes or node_of(f.id, TSDO) in bus.nodes:
            continue
        msg, sig = decode_dbc(db, net, bus, f, errors)
        if msg is not None and msg.name == "NMT":
            continue  # boot_events placed it
        if msg is not None and not msg.name.startswith("Heartbeat_Node"):
            bus.err(errors, f, f"{msg.name} before the first SYNC")
        elif msg is not None and sig["State"] not in (BOOTUP, PRE_OPERATIONAL, OPERATIONAL):
            bus.err(errors, f, f"{msg.name} in state 0x{sig['State']:02X} during the boot")
    for node in bus.nodes:
        check_boot_node(net, bus, node, boot, ev[node], errors)


# ---- the cycles: SYNC, PDOs, TIME, heartbeats, EMCY -------------------------------------------

def due_tpdos(net, node, k, counter, countdown):
    """The TPDOs (DBC names) due at SYNC k (1-based), CiA 301 7.5.2.35; countdown carries state."""
    due = []
    for j, p in enumerate(net["tpdo"]):
        t, start = int(p["transmission"]), int(p.get("sync_start", 0))
        if not 1 <= t <= 240:
            continue  # acyclic or event driven: not bound to a SYNC
        if countdown.get((node, j)) is None:
            countdown[(node, j)] = -1 if start else t
        if countdown[(node, j)] < 0:
            if counter != start:
                continue
        else:
            countdown[(node, j)] -= 1
            if countdown[(node, j)] > 0:
                continue
        countdown[(node, j)] = t
        due.append(f"TPDO{j + 1}_Node{node}")
    return due


def check_cycle(net, bus, k, sync, msgs, countdown, lockstep, errors):
    counter = (k - 1) % net["overflow"] + 1 if net["overflow"] else None
    got = sync.data[0] if sync.data else None
    if got != counter:
        bus.err(errors, sync, f"SYNC {k}: counter {got}, expected {counter}")
    want = collections.Counter()
    for node in bus.nodes:
        want.update(f"RPDO{j + 1}_Node{node}" for j in range(len(net["rpdo"])))
        want.update(due_tpdos(net, node, k, counter or 0, countdown))
    names = [m.name for m in msgs]
    pdos = collections.Counter(n for n in names if n.startswith(("RPDO", "TPDO")))
    if pdos != want:
        bus.err(errors, sync, f"SYNC {k}: PDOs {sorted(pdos.elements())}, expected {sorted(want.elements())}")
    tp = [i for i, n in enumerate(names) if n.startswith("TPDO")]
    rp = [i for i, n in enumerate(names) if n.startswith("RPDO")]
    if tp and rp and min(rp) < max(tp):
        bus.err(errors, sync, f"SYNC {k}: an RPDO before the last TPDO of the cycle")
    if lockstep:
        times = [i for i, n in enumerate(names) if n == "TIME"]
        if len(times) != 1 or (tp and times[0] < max(tp)) or (rp and times[0] > min(rp)):
            bus.err(errors, sync, f"SYNC {k}: {len(times)} TIME frames, expected one between the TPDOs and RPDOs")


def check_heartbeats(net, bus, beats, errors):
    """beats: name -> [(SYNC number, frame, state)]; each OPERATIONAL, a period apart."""
    rate = 1e6 / net["period_us"]
    for name, seen in sorted(beats.items()):
        ms = net["master_hb_ms"] if name == "Heartbeat_Master" else net["hb_ms"]
        gap = round(ms * rate / 1000)
        for k, f, state in seen:
            if state != OPERATIONAL:
                bus.err(errors, f, f"{name} in state 0x{state:02X} after the first SYNC, expected 0x05")
        steps = sorted({b[0] - a[0] for a, b in zip(seen, seen[1:])})
        if steps and steps != [gap]:
            bus.err(errors, None, f"{name}: SYNCs between heartbeats {steps}, expected {gap} ({ms} ms)")
        if not seen:
            bus.err(errors, None, f"{name}: no heartbeat after the first SYNC")


def check_status(bus, enabled, errors):
    for node in bus.nodes:
        if enabled.get(node) is None:
            bus.err(errors, None, f"node {node}: no status word with OPERATION ENABLED in the run")


def check_cycles(net, db, bus, frames, lockstep, errors):
    beats = {f"Heartbeat_Node{n}": [] for n in bus.nodes}
    beats["Heartbeat_Master"] = []
    countdown, enabled, k, sync, body = {}, {}, 0, None, []
    for f in frames + [None]:
        if f is None or f.id == SYNC:
            if sync is not None:
                check_cycle(net, bus, k, sync, [m for m, _ in body], countdown, lockstep, errors)
            if f is None:
                break
            k, sync, body = k + 1, f, []
        if node_of(f.id, RSDO) in bus.nodes or node_of(f.id, TSDO) in bus.nodes or f.id == NMT:
            bus.err(errors, f, f"0x{f.id:03X} ({'NMT' if f.id == NMT else 'SDO'}) after the first SYNC")
            continue
        msg, sig = decode_dbc(db, net, bus, f, errors)
        if msg is None or f.id == SYNC:
            continue
        body.append((msg, sig))
        if msg.name in beats:
            beats[msg.name].append((k, f, sig["State"]))
        elif msg.name.startswith("EMCY") and sig["ErrorCode"] != 0:
            bus.err(errors, f, f"{msg.name} error code 0x{sig['ErrorCode']:04X}")
        if "Statusword" in sig:
            node = int(msg.name.rsplit("Node", 1)[1])
            if sig["Statusword"] & STATUS_MASK == OPERATION_ENABLED:
                enabled.setdefault(node, k)
            if sig["Statusword"] & FAULT_BIT:
                bus.err(errors, f, f"node {node}: status word 0x{sig['Statusword']:04X} with the fault bit")
    bus.syncs = k
    check_heartbeats(net, bus, beats, errors)
    check_status(bus, enabled, errors)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dbc", required=True, help="irb140-dbc-gen BUSFILE's output")
    ap.add_argument("--bus-file", required=True)
    ap.add_argument("--bus", required=True, help="the interfaces of the file's buses, comma-separated")
    ap.add_argument("--mode", help="the executive's --mode (default: the file's)")
    ap.add_argument("--cycles", type=int, help="the executive's cycle count")
    ap.add_argument("--lockstep", action="store_true", help="one TIME per SYNC (the plant's lockstep answer)")
    ap.add_argument("log")
    a = ap.parse_args()
    db = cantools.database.load_file(a.dbc)
    net = load_net(a.bus_file, a.mode)
    ifaces = a.bus.split(",")
    if len(ifaces) != len(net["buses"]):
        sys.exit(f"check_candump: --bus names {len(ifaces)} interfaces, the bus file has {len(net['buses'])} buses")
    errors = []
    buses = {i: Bus(name, i, nodes) for i, (name, nodes) in zip(ifaces, net["buses"])}
    for f in read_log(a.log, errors):
        if f.iface not in buses:
            errors.append(f"line {f.line}: a frame on {f.iface}, not one of {a.bus}")
        else:
            buses[f.iface].frames.append(f)
    for bus in buses.values():
        first = next((i for i, f in enumerate(bus.frames) if f.id == SYNC), len(bus.frames))
        check_boot(net, db, bus, bus.frames[:first], errors)
        check_cycles(net, db, bus, bus.frames[first:], a.lockstep, errors)
        if a.cycles is not None and bus.syncs != a.cycles:
            bus.err(errors, None, f"{bus.syncs} SYNCs in the log, the executive ran {a.cycles} cycles")
        if not bus.syncs:
            bus.err(errors, None, "no SYNC in the log")
    for e in errors[:40]:
        print("FAIL", e)
    for bus in buses.values():
        c = bus.counts
        kinds = lambda p: sum(v for n, v in c.items() if n.startswith(p))  # noqa: E731
        print(f"candump bus {bus.name} ({bus.iface}, nodes {bus.nodes}): {len(bus.frames)} frames, "
              f"{bus.sdo_transfers} SDO transfers, {bus.syncs} SYNC, {kinds('RPDO')} RPDO, "
              f"{kinds('TPDO')} TPDO, {c['TIME']} TIME, {kinds('Heartbeat')} heartbeats, {kinds('EMCY')} EMCY")
    total = sum(len(b.frames) for b in buses.values())
    print(f"candump: {total} frames on {len(buses)} buses checked against {a.bus_file} and its DBC; {len(errors)} errors")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
