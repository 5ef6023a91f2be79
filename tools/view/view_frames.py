"""Telemetry as the page plays it: a frame every N control cycles (q, q*, TCP desired and
actual, error, move, controller), the executive's status changes, the run's largest TCP error.

One builder serves the replay of a log and the live subscriber, so both show the same thing.
Messages are told apart by their LCM fingerprint, whatever their channel is called. Only what
a frame keeps is decoded: the cycle and the TCP error are read at their fixed offsets, so the
live subscriber keeps up with a lockstep run's thousands of messages a second.
"""
import math
import os
import struct
import sys

# Offsets in the encoded messages (lcm_types/*.lcm): 8-byte fingerprint, int64 utime, int64 cycle.
CYCLE_OFFSET = 16
TCP_ACTUAL_OFFSET = 24 + 7 * 8        # after desired[7]
TCP_ERROR_OFFSET = TCP_ACTUAL_OFFSET + 7 * 8
CONTROLLERS = {1: "CTC", 2: "PID", 3: "PD+G"}
# A live run keeps this many frames (an hour at a frame every 10 ms); older ones are dropped.
MAX_FRAMES = 360000


def load_types(types_dir):
    """The lcm-gen Python classes by fingerprint: {fingerprint: class}."""
    sys.path.insert(0, types_dir)
    import irb140_msg_index  # noqa: E402  (beside the lcm-gen types, lcm_types/)
    return irb140_msg_index.by_fingerprint()


def find_types_dir(explicit):
    """--types, $IRB140_LCM_PYTHON, or the build tree next to this file."""
    here = os.path.dirname(os.path.realpath(__file__))
    for c in (explicit, os.environ.get("IRB140_LCM_PYTHON"), os.path.join(here, "..", "..", "build", "lcm_types", "python")):
        if c and os.path.isdir(os.path.join(c, "irb140_msg")):
            return os.path.abspath(c)
    raise SystemExit("irb140-view: cannot find the generated LCM types (irb140_msg); give --types DIR "
                     "(the build's lcm_types/python)")


def _cycle(data):
    return struct.unpack_from(">q", data, CYCLE_OFFSET)[0]


def _num(x):
    """A number for JSON: NaN and infinities (a drive fault's garbage) become null."""
    return x if math.isfinite(x) else None


def _nums(xs):
    return [_num(x) for x in xs]


class FrameBuilder:
    """Frames of one run. feed() takes every message in arrival order; a frame starts with the
    first joint state at or past the next multiple of `every` cycles and takes the controller
    state and TCP pose of the same cycle."""

    def __init__(self, types, every, program_names=None):
        self.types = {cls.__name__: fp for fp, cls in types.items()}
        self.decoders = types
        self.every = every
        self.program_names = program_names
        self.run = 0
        self._reset()

    def _reset(self):
        self.frames = []
        self.first_seq = 0          # sequence number of frames[0] (older ones were dropped)
        self.statuses = []
        self.rate_hz = None
        self.pending = None
        self.next_cycle = 0
        self.last_cycle = None
        self.max_error = None
        self.messages = 0

    def feed(self, data):
        """One encoded message. Returns True when it started a new run (the cycle went back)."""
        fp = data[:8]
        self.messages += 1
        if fp == self.types.get("joint_state_t"):
            return self._joint_state(data)
        if fp == self.types.get("controller_state_t"):
            self._controller_state(data)
        elif fp == self.types.get("tcp_pose_t"):
            self._tcp_pose(data)
        elif fp == self.types.get("exec_status_t"):
            self._exec_status(self.decoders[fp].decode(data))
        elif fp == self.types.get("loop_stats_t"):
            self.rate_hz = self.decoders[fp].decode(data).rate_hz
        return False

    def _joint_state(self, data):
        cycle = _cycle(data)
        new_run = self.last_cycle is not None and cycle < self.last_cycle
        if new_run:
            statuses, rate = self.statuses[-1:], self.rate_hz
            self._reset()
            self.run += 1
            # the status and rate seen just before belong to the new run's executive
            self.statuses, self.rate_hz = [dict(s, c=0) for s in statuses], rate
        self.last_cycle = cycle
        if cycle < self.next_cycle:
            return new_run
        self.commit()
        msg = self.decoders[data[:8]].decode(data)
        self.pending = {"c": cycle, "q": _nums(msg.q), "qd": None, "m": -1, "k": None, "pt": None,
                        "a": None, "d": None, "e": None, "oe": None}
        self.next_cycle = (cycle // self.every + 1) * self.every
        return new_run

    def _controller_state(self, data):
        if self.pending is None or _cycle(data) != self.pending["c"]:
            return
        msg = self.decoders[data[:8]].decode(data)
        self.pending.update(qd=_nums(msg.q_des), m=msg.move_index, k=CONTROLLERS.get(msg.controller, str(msg.controller)),
                            pt=_num(msg.t))

    def _tcp_pose(self, data):
        # the largest error of the run over every message, not only the frames'
        err = struct.unpack_from(">d", data, TCP_ERROR_OFFSET)[0]
        cycle = _cycle(data)
        if math.isfinite(err) and (self.max_error is None or err > self.max_error["e"]):
            self.max_error = {"e": err, "c": cycle, "a": _nums(struct.unpack_from(">3d", data, TCP_ACTUAL_OFFSET))}
        if self.pending is None or cycle != self.pending["c"]:
            return
        msg = self.decoders[data[:8]].decode(data)
        self.pending.update(a=_nums(msg.actual[:3]), d=_nums(msg.desired[:3]), e=_num(msg.position_error),
                            oe=_num(msg.orientation_error))

    def _exec_status(self, msg):
        status = {"c": self.last_cycle or 0, "state": msg.state_name, "fault": msg.fault_reason,
                  "program": msg.program, "running": bool(msg.running), "move_count": msg.move_count,
                  "duration": _num(msg.program_duration), "controller": CONTROLLERS.get(msg.controller, str(msg.controller))}
        last = self.statuses[-1] if self.statuses else None
        if last and all(last[k] == status[k] for k in status if k not in ("c", "moves")):
            return
        names = self.program_names.names(msg.program, msg.move_count) if self.program_names else None
        status["moves"] = names
        self.statuses.append(status)

    def commit(self):
        """Close the frame being filled (at the next frame, at the end of a log, or when a reader
        asks for the newest frames of a live run once its controller state is in)."""
        if self.pending is not None:
            self.frames.append(self.pending)
            self.pending = None
            if len(self.frames) > MAX_FRAMES + MAX_FRAMES // 10:  # in chunks: not a list shift per frame
                drop = len(self.frames) - MAX_FRAMES
                del self.frames[:drop]
                self.first_seq += drop

    def snapshot(self, since, run=None):
        """What a page needs after frame number `since` of run `run`: the newest frames and
        everything small. A page that asks for another run (or for frames not yet made) gets the
        current run from its start."""
        if self.pending is not None and self.pending["qd"] is not None:
            self.commit()
        if (run is not None and run != self.run) or since > self.first_seq + len(self.frames):
            since = 0
        start = max(since, self.first_seq) - self.first_seq
        return {"run": self.run, "first_seq": self.first_seq, "since": start + self.first_seq,
                "frames": self.frames[start:], "statuses": self.statuses, "rate_hz": self.rate_hz or 1000.0,
                "rate_known": self.rate_hz is not None, "max_error": self.max_error, "every": self.every,
                "messages": self.messages}


def read_log(path, builder, progress=None):
    """Feed every message of an LCM log (lcm_eventlog format) to the builder. A log holding
    several runs (cycle going back) keeps the last."""
    import lcm
    size = max(os.path.getsize(path), 1)
    log = lcm.EventLog(path, "r")
    n = 0
    for event in log:
        builder.feed(event.data)
        n += 1
        if progress and n % 20000 == 0:
            progress(log.tell() / size)
    builder.commit()
    if progress:
        progress(1.0)
    return n
