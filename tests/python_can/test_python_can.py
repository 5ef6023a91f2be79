#!/usr/bin/env python3
"""python-can's udp_multicast interface and the user-space CAN bus (docs/can-bus.md), both ways.

1. python-can sends classical, extended, RTR, FD (BRS, ESI, a length padded to 16) and error
   frames, with malformed datagrams between them: the C side (udpbus_peer) decodes each frame
   field by field as python-can's SocketCAN interface maps a Message to a canid_t, and counts
   every malformed datagram.
2. The C side sends frames: python-can receives each with the same fields, and each datagram
   is byte for byte what python-can's own pack_message makes of that Message, sent from the
   C handle's node id (its source port).
3. `python -m can.logger` records frames the C side sent: the candump log's lines.

Expected values are python-can's (its Message, pack_message, dlc2len) or written out here.
Usage: test_python_can.py --peer UDPBUS_PEER --port PORT   (uses PORT, PORT+1, PORT+2)
Prints PASS as its last line; every failed check exits 1 before it.
"""
import argparse
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time

import can
import msgpack
from can.interfaces.udp_multicast.bus import GeneralPurposeUdpMulticastBus
from can.interfaces.udp_multicast.utils import pack_message, unpack_message
from can.util import dlc2len, len2dlc

GROUP = "239.255.40.1"
# <linux/can.h> canid_t flags and the C side's frame flags (IRB140_CAN_FLAG_*)
EFF, RTR, ERR = 0x80000000, 0x40000000, 0x20000000
FD, BRS, ESI = 0x01, 0x02, 0x04
WAIT_S = 20  # only a lost datagram waits this long


def fail(what):
    print(f"FAIL: {what}")
    sys.exit(1)


def check(cond, what):
    if not cond:
        fail(what)


def frames():
    """The frames of the test, as python-can Messages."""
    m = can.Message
    return [
        m(arbitration_id=0x123, is_extended_id=False, data=bytes(range(1, 9))),
        m(arbitration_id=0x7FF, is_extended_id=False, data=b""),
        m(arbitration_id=0x1ABCDEF0, is_extended_id=True, data=b"\xaa\xbb\xcc"),
        m(arbitration_id=0x181, is_extended_id=False, is_remote_frame=True, dlc=4),
        m(arbitration_id=0x18FF0001, is_extended_id=True, is_remote_frame=True, dlc=0),
        m(arbitration_id=0x200, is_extended_id=False, is_fd=True, bitrate_switch=True,
          data=bytes(range(64))),
        m(arbitration_id=0x1F000001, is_extended_id=True, is_fd=True, error_state_indicator=True,
          data=bytes(range(100, 112))),
        # bus-off and a controller problem (CAN_ERR_BUSOFF | CAN_ERR_CRTL), TX error passive
        # (CAN_ERR_CRTL_TX_PASSIVE in data[1]), TX error counter 130 in data[6]
        m(arbitration_id=0x044, is_extended_id=False, is_error_frame=True,
          data=bytes([0, 0x20, 0, 0, 0, 0, 130, 0])),
    ]


def c_text(msg):
    """The frame as the C side prints it: python-can's SocketCAN mapping of a Message to a
    canid_t (error frames carry no EFF flag, as the kernel's), its length and data."""
    can_id = msg.arbitration_id
    if msg.is_error_frame:
        can_id |= ERR
    else:
        can_id |= (EFF if msg.is_extended_id else 0) | (RTR if msg.is_remote_frame else 0)
    flags = (FD if msg.is_fd else 0) | (BRS if msg.bitrate_switch else 0) | \
            (ESI if msg.error_state_indicator else 0)
    data = msg.data.hex() if msg.data and not msg.is_remote_frame else "-"
    return f"{can_id:08x} {msg.dlc} {flags:02x} {data}"


def malformed_datagrams():
    """Datagrams a python-can receiver would refuse (each stops its receive thread)."""
    good = msgpack.unpackb(pack_message(can.Message(arbitration_id=0x10, is_extended_id=False,
                                                    data=b"\x01\x02")))

    def variant(**change):
        d = dict(good)
        for k, v in change.items():
            if v is None:
                del d[k]
            else:
                d[k] = v
        return msgpack.packb(d, use_bin_type=True)

    return [
        random.Random(5).randbytes(40),
        variant(dlc=None),                 # a key missing
        variant(data="\x01\x02"),          # data as str, not bin
        variant(dlc=3),                    # dlc does not match the data
        variant(dlc=12, data=bytes(12)),   # an FD length on a classical frame
        variant(is_fd="yes"),              # a flag that is no bool
        msgpack.packb([1, 2, 3]),          # no map at all
    ]


def python_to_c(peer, port):
    msgs = frames()
    # an FD length that is no CAN FD length: the C side pads it, as an FD controller does
    odd = can.Message(arbitration_id=0x300, is_extended_id=False, is_fd=True, data=bytes(range(13)))
    bad = malformed_datagrams()
    proc = subprocess.Popen([peer, f"udp://{GROUP}:{port}", "receive", str(len(msgs) + 1)],
                            stdout=subprocess.PIPE, text=True)
    ready = proc.stdout.readline().split()
    check(len(ready) == 2 and ready[0] == "ready", f"the C receiver did not start: {ready}")
    bus = can.Bus(interface="udp_multicast", channel=GROUP, port=port, hop_limit=0, fd=True)
    try:
        for k, msg in enumerate(msgs + [odd]):
            if k < len(bad):
                bus._multicast.send(bad[k])  # python-can's own socket: the same path, in order
            bus.send(msg)
    finally:
        bus.shutdown()
    out, _ = proc.communicate(timeout=WAIT_S + 10)
    check(proc.returncode == 0, f"the C receiver failed (exit {proc.returncode})")
    lines = out.splitlines()
    got = [line[len("frame "):] for line in lines if line.startswith("frame ")]
    padded = dlc2len(len2dlc(len(odd.data)))
    check(padded == 16, f"python-can pads 13 FD bytes to {padded}")
    want = [c_text(m) for m in msgs]
    want.append(f"00000300 {padded} {FD:02x} {(odd.data + bytes(padded - 13)).hex()}")
    for w, g in zip(want, got):
        check(w == g, f"python-can sent '{w}', the C side decoded '{g}'")
    check(len(got) == len(want), f"{len(got)} frames decoded of {len(want)}")
    check(lines[-1] == f"stats rx_malformed={len(bad)} rx_filtered=0",
          f"malformed datagrams: {lines[-1]} (want {len(bad)})")
    print(f"python-can -> C: {len(want)} frames decoded field by field, {len(bad)} malformed counted")


def fields(msg):
    return (msg.arbitration_id, msg.is_extended_id, msg.is_remote_frame, msg.is_error_frame,
            msg.dlc, bytes(msg.data), msg.is_fd, msg.bitrate_switch, msg.error_state_indicator,
            msg.channel)


def c_to_python(peer, port):
    msgs = frames()
    bus = can.Bus(interface="udp_multicast", channel=GROUP, port=port, hop_limit=0, fd=True)
    raw = GeneralPurposeUdpMulticastBus(GROUP, port, 0)
    try:
        done = subprocess.run([peer, f"udp://{GROUP}:{port}", "send", *[c_text(m) for m in msgs]],
                              check=True, timeout=WAIT_S, stdout=subprocess.PIPE, text=True)
        node = int(done.stdout.split()[1])
        for sent in msgs:
            got = bus.recv(WAIT_S)
            check(got is not None, f"python-can received nothing for {c_text(sent)}")
            check(fields(got) == fields(sent), f"C sent {fields(sent)}, python-can got {fields(got)}")
            data, sender, _ = raw.recv(WAIT_S)
            check(sender == ("127.0.0.1", node), f"sent from {sender}, not from the C handle's node id {node}")
            ts = msgpack.unpackb(data)["timestamp"]
            check(isinstance(ts, float) and ts > 1e9, f"timestamp {ts!r} is no float in seconds")
            again = pack_message(unpack_message(data))
            check(data == again, f"datagram {data.hex()} is not python-can's {again.hex()}")
            mine = can.Message(timestamp=ts, **{k: getattr(sent, k) for k in (
                "arbitration_id", "is_extended_id", "is_remote_frame", "is_error_frame", "dlc",
                "data", "is_fd", "bitrate_switch", "error_state_indicator")})
            check(data == pack_message(mine), f"datagram {data.hex()} is not {pack_message(mine).hex()}")
        check(bus.recv(0) is None, "python-can received more frames than the C side sent")
    finally:
        raw.shutdown()
        bus.shutdown()
    print(f"C -> python-can: {len(msgs)} frames with the same fields, datagrams byte for byte python-can's")


def socket_inodes(pid):
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except FileNotFoundError:  # closed since the listing (the logger reads files as it starts)
            continue
        if link.startswith("socket:["):
            inodes.add(link[8:-1])
    return inodes


def queued_bytes(pid, port):
    """Bytes waiting in the receive queues of pid's UDP sockets on port (/proc/net/udp)."""
    inodes, total = socket_inodes(pid), 0
    with open("/proc/net/udp") as f:
        for line in f.readlines()[1:]:
            cols = line.split()
            if int(cols[1].split(":")[1], 16) == port and cols[9] in inodes:
                total += int(cols[4].split(":")[1], 16)
    return total


def logger(peer, port, workdir):
    log = os.path.join(workdir, "bus.log")
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "can.logger", "-i", "udp_multicast", "-c", GROUP,
                             "-f", log, "--bus-kwargs", f"port={port}", "hop_limit=0"],
                            stdout=subprocess.PIPE, text=True, env=env)
    try:
        for line in proc.stdout:
            if line.startswith("Can Logger"):
                break
        else:
            fail("can.logger did not start")
        raw = GeneralPurposeUdpMulticastBus(GROUP, port, 0)
        sent = [c_text(m) for m in frames()] + ["00000555 1 00 ff"]  # the last one: see below
        subprocess.run([peer, f"udp://{GROUP}:{port}", "send", *sent], check=True, timeout=WAIT_S,
                       stdout=subprocess.DEVNULL)
        for _ in sent:  # delivered to every socket on the port, the logger's too
            check(raw.recv(WAIT_S) is not None, "a frame the C side sent never arrived")
        raw.shutdown()
        # The logger writes each frame before it reads the next: once its queue is empty, it
        # has read the last frame, so every frame before it is written.
        deadline = time.monotonic() + WAIT_S
        while True:
            check(proc.poll() is None, f"can.logger exited ({proc.returncode}) before reading every frame")
            if not queued_bytes(proc.pid, port):
                break
            check(time.monotonic() < deadline, "can.logger stopped reading its socket")
            os.sched_yield()
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=WAIT_S)
    with open(log) as f:
        lines = [line.rstrip("\n") for line in f]
    want = ["123#0102030405060708 R", "7FF# R", "1ABCDEF0#AABBCC R", "181#R R", "18FF0001#R R",
            "200##1" + bytes(range(64)).hex().upper() + " R",
            "1F000001##2" + bytes(range(100, 112)).hex().upper() + " R",
            "20000080#0020000000008200"]  # python-can logs every error frame as CAN_ERR_BUSERROR
    got = [re.sub(r"^\(\d+\.\d+\) \S+ ", "", line) for line in lines][:len(want)]
    for w, g in zip(want, got):
        check(w == g, f"can.logger logged '{g}', want '{w}'")
    check(len(got) == len(want), f"can.logger logged {len(got)} of {len(want)} frames: {lines}")
    print(f"can.logger: {len(want)} frames the C side sent, logged as candump lines")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--peer", required=True, help="the udpbus_peer program")
    ap.add_argument("--port", type=int, required=True, help="first of three bus ports")
    args = ap.parse_args()
    print(f"python-can {can.__version__}, msgpack {'.'.join(map(str, msgpack.version))}")
    python_to_c(args.peer, args.port)
    c_to_python(args.peer, args.port + 1)
    with tempfile.TemporaryDirectory() as workdir:
        logger(args.peer, args.port + 2, workdir)
    print("PASS")


if __name__ == "__main__":
    main()
