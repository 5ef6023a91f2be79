#!/usr/bin/env python3
"""Executed instructions and floating-point arithmetic per call, from a callgrind profile taken
with --dump-instr=yes --compress-pos=no --compress-strings=no and the binary's disassembly:
each add/sub/mul/div/sqrt instruction's execution count times its lanes (sd 1, pd xmm 2,
pd ymm 4), summed over the functions whose names start with PREFIX (self cost: inlined code
counts, called functions do not), divided by CALLS.

Usage: callgrind-flops.py PROFILE BINARY PREFIX CALLS   (bench/bench_count.c shows a run)"""
import re
import subprocess
import sys

if len(sys.argv) != 5:
    sys.exit(__doc__)
prof, binary, prefix, calls = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
dis = subprocess.run(["objdump", "-d", "--no-show-raw-insn", binary], capture_output=True, text=True).stdout
op = {}
for line in dis.splitlines():
    m = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)", line)
    if m:
        op[int(m.group(1), 16)] = (m.group(2), m.group(3))
counts = {}
fn = None
skip = False  # the line after calls= is a call's inclusive cost, not the caller's own
for line in open(prof):
    if line.startswith("fn="):
        fn = line[3:].strip()
        continue
    if line.startswith(("cfn=", "calls=", "cob=", "cfi=", "cfl=")):
        skip = line.startswith("calls=")
        continue
    m = re.match(r"(0x[0-9a-f]+) \d+ (\d+)", line)
    if not m or not fn or not fn.startswith(prefix):
        continue
    if skip:
        skip = False
        continue
    a, n = int(m.group(1), 16), int(m.group(2))
    counts[a] = counts.get(a, 0) + n
fl = 0
ins = 0
for a, n in counts.items():
    ins += n
    mn, args = op.get(a, ("?", ""))
    base = re.match(r"v?(add|sub|mul|div|sqrt)(sd|pd)$", mn)
    if base:
        lanes = 1 if base.group(2) == "sd" else (4 if "ymm" in args else 2)
        fl += n * lanes
print(f"{prefix}: {ins / calls:.0f} instructions, {fl / calls:.0f} flops per call")
