#!/usr/bin/env python3
"""Decode frames made by the library (dump_frames) with cantools and the DBC; compare every
signal. Fails when a frame's id, length or FD flag disagrees with the DBC, when a signal's
value differs, or when some message or signal of the DBC was never exercised."""
import argparse
import json
import subprocess
import sys

import cantools


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dump", required=True, help="the dump_frames program")
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--dump-arg", action="append", default=[], help="an argument of the dump program")
    a = ap.parse_args()
    db = cantools.database.load_file(a.dbc)
    out = subprocess.run([a.dump] + a.dump_arg, check=True, capture_output=True, text=True).stdout
    seen_sig, errors, frames = set(), [], 0
    for line in out.splitlines():
        rec = json.loads(line)
        data = bytes.fromhex(rec["data"])
        msg = db.get_message_by_frame_id(rec["id"])
        frames += 1
        if msg.length != len(data):
            errors.append(f"{msg.name}: length {len(data)}, DBC {msg.length}")
        if bool(msg.is_fd) != bool(rec["fd"]):
            errors.append(f"{msg.name}: FD flag {rec['fd']}, DBC is_fd {msg.is_fd}")
        decoded = msg.decode(data, decode_choices=False, scaling=True)
        if set(decoded) != set(rec["signals"]):
            errors.append(f"{msg.name}: signals {sorted(decoded)} vs library {sorted(rec['signals'])}")
        for name, want in rec["signals"].items():
            got = decoded.get(name)
            seen_sig.add((msg.name, name))
            tol = 0.5e-4 if isinstance(want, float) else 0
            if got is None or abs(got - want) > tol:
                errors.append(f"{msg.name}.{name}: cantools {got}, library {want} (data {rec['data']})")
    for msg in db.messages:
        for s in msg.signals:
            if (msg.name, s.name) not in seen_sig:
                errors.append(f"{msg.name}.{s.name} never exercised")
    for e in errors[:30]:
        print("FAIL", e)
    print(f"{frames} frames, {len(seen_sig)} signals of {len(db.messages)} messages compared, "
          f"{len(errors)} mismatches")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
