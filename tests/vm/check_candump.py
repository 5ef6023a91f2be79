#!/usr/bin/env python3
"""Check a candump -l log of a plant + executive run over SocketCAN with the DBC (tests/vm).

Every frame must be a message of the DBC with its length and FD flag and decode with cantools.
Every cycle must be SYNC, then the six drives' feedback, then the six commands (13 frames),
each carrying the SYNC's counter; the SYNC counter steps by one (mod 256); no EMCY with an
error code. With --cycles, the number of SYNCs must equal the executive's cycle count."""
import argparse
import re
import sys

import cantools

LINE = re.compile(r"^\((\d+\.\d+)\) (\S+) ([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})(##[0-9A-Fa-f]|#)([0-9A-Fa-f]*)$")
SYNC, FEEDBACK, COMMAND, EMCY, HEARTBEAT = 0x080, 0x180, 0x200, 0x080, 0x700
DRIVES = range(1, 7)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--cycles", type=int, help="the executive's cycle count")
    ap.add_argument("log")
    a = ap.parse_args()
    db = cantools.database.load_file(a.dbc)
    errors = []
    counts = {}
    cycles = []  # [(sync counter, [(id, decoded)...])]
    emcy = 0
    with open(a.log) as f:
        for n, line in enumerate(f, 1):
            m = LINE.match(line.strip())
            if not m:
                errors.append(f"line {n}: not a candump log line: {line.strip()!r}")
                continue
            fid, fd, data = int(m.group(3), 16), m.group(4) != "#", bytes.fromhex(m.group(5))
            try:
                msg = db.get_message_by_frame_id(fid)
            except KeyError:
                errors.append(f"line {n}: id 0x{fid:03x} not in the DBC")
                continue
            if len(data) != msg.length or bool(msg.is_fd) != fd:
                errors.append(f"line {n}: {msg.name}: {len(data)} bytes fd={fd}, DBC {msg.length} fd={msg.is_fd}")
                continue
            try:
                sig = msg.decode(data, decode_choices=False)
            except Exception as e:  # cantools raises several types
                errors.append(f"line {n}: {msg.name} does not decode: {e}")
                continue
            counts[msg.name] = counts.get(msg.name, 0) + 1
            if fid == SYNC:
                cycles.append((sig["SyncCounter"], []))
            elif fid & 0x780 in (FEEDBACK, COMMAND):
                if not cycles:
                    errors.append(f"line {n}: {msg.name} before the first SYNC")
                else:
                    cycles[-1][1].append((fid, sig))
            elif fid & 0x780 == EMCY:
                emcy += 1
                if sig["EmcyCode"] != 0:
                    errors.append(f"line {n}: {msg.name} code 0x{sig['EmcyCode']:04x}")
    want = [FEEDBACK + d for d in DRIVES], [COMMAND + d for d in DRIVES]
    bad_cycles = 0
    for i, (counter, frames) in enumerate(cycles):
        ids = [fid for fid, _ in frames]
        problem = None
        if len(ids) != 12 or sorted(ids[:6]) != want[0] or sorted(ids[6:]) != want[1]:
            problem = f"frames {' '.join(f'{x:03x}' for x in ids)}"
        elif any(s["SyncCounter"] != counter for _, s in frames):
            problem = f"sync counters {[s['SyncCounter'] for _, s in frames]} in cycle of SYNC {counter}"
        elif i and counter != (cycles[i - 1][0] + 1) % 256:
            problem = f"SYNC counter {counter} after {cycles[i - 1][0]}"
        if problem:
            bad_cycles += 1
            if bad_cycles <= 10:
                errors.append(f"cycle {i}: {problem}")
    if bad_cycles:
        errors.append(f"{bad_cycles} of {len(cycles)} cycles are not SYNC + 6 feedback + 6 commands")
    if a.cycles is not None and a.cycles != len(cycles):
        errors.append(f"{len(cycles)} SYNCs in the log, the executive ran {a.cycles} cycles")
    if not cycles:
        errors.append("no SYNC in the log")
    proto = sum(1 + len(f) for _, f in cycles)
    total = sum(counts.values())
    for e in errors[:40]:
        print("FAIL", e)
    print(f"candump: {total} frames decoded with the DBC ({len(counts)} messages), {len(cycles)} cycles, "
          f"{proto} SYNC/feedback/command frames = {proto / max(len(cycles), 1):.3f} per cycle, "
          f"{total - proto - emcy} heartbeats, {emcy} EMCY; {len(errors)} errors")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
