"""The bindings return exactly what the C library computes: every value compared bit for bit
with the C helper c_reference.c (same inputs sent as hex floats, results read back as hex)."""
import numpy as np
import pytest

import irb140
from conftest import hexs, random_states, unhex

N = 67  # not a multiple of the batched forms' 4 lanes: the last block is partly filled
ONE = {"fk": irb140.fk, "fk_pose": irb140.fk_pose, "jacobian": irb140.jacobian,
       "pose_jacobian": irb140.pose_jacobian, "crba": irb140.crba, "gravity": irb140.gravity}
TWO = {"jdot": irb140.jacobian_dot_qd, "coriolis": irb140.coriolis, "energy": irb140.energy}
THREE = {"rnea": irb140.rnea, "regressor": irb140.regressor, "aba": irb140.aba, "fd": irb140.forward_dynamics}


def _inputs(name, q, qd, qdd):
    return (q,) if name in ONE else (q, qd) if name in TWO else (q, qd, qdd)


@pytest.mark.parametrize("name", list(ONE) + list(TWO) + list(THREE))
def test_single_and_batch_bit_for_bit(name, model, data, c_reference):
    q, qd, x3 = random_states(model, N)
    fn = {**ONE, **TWO, **THREE}[name]
    lines = c_reference([f"{name} " + " ".join(hexs(a[i]) for a in _inputs(name, q, qd, x3)) for i in range(N)])
    expected = np.array([unhex(line) for line in lines])
    batch = fn(model, data, *_inputs(name, q, qd, x3))
    assert batch.shape[0] == N
    assert np.array_equal(batch.reshape(N, -1), expected), f"{name}: batch differs from C"
    for i in range(0, N, 7):
        single = fn(model, data, *(a[i] for a in _inputs(name, q, qd, x3)))
        assert np.array_equal(single.ravel(), expected[i]), f"{name}: state {i} differs from C"
    out = np.empty_like(batch)
    assert fn(model, data, *_inputs(name, q, qd, x3), out=out) is out
    assert np.array_equal(out, batch)


def test_parameters(model, c_reference):
    assert np.array_equal(model.parameters(), unhex(c_reference(["params"])[0]))


def test_ik_all_solutions_and_labels(model, data, c_reference):
    q, _, _ = random_states(model, 20, seed=3)
    poses = irb140.fk_pose(model, data, q)
    lines = iter(c_reference([f"ik {hexs(p)}" for p in poses]))
    for p in poses:
        count = int(next(lines))
        sols = irb140.ik(model, p)
        assert len(sols) == count
        for s in sols:
            v = next(lines).split()
            assert np.array_equal(s.q, np.array([float.fromhex(x) for x in v[:6]]))
            assert (s.shoulder, s.elbow, s.wrist) == tuple(int(x) for x in v[6:])
            assert s.label == ("front" if s.shoulder > 0 else "back") + "/" + ("up" if s.elbow > 0 else "down") + \
                "/" + ("noflip" if s.wrist > 0 else "flip")


def test_trajectory_samples(model, c_reference):
    traj = irb140.Trajectory(model, irb140.Program.thesis(True))
    t = np.linspace(0.0, traj.duration, 401)
    rows = np.array([unhex(line) for line in c_reference([f"traj {len(t)} " + hexs(t)])])
    s = traj.sample(t)
    ours = np.hstack([s["q"], s["qd"], s["qdd"], s["pose"]])
    assert np.array_equal(ours, rows)


def _fnv(a):
    h = 14695981039346656037
    for b in np.ascontiguousarray(a).tobytes():
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


@pytest.mark.parametrize("kind", ["ctc 100", "pid"])
def test_simulation_series_and_table(kind, model, c_reference):
    head, qf, hashes = c_reference([f"sim {kind}"])
    traj = irb140.Trajectory(model, irb140.Program.thesis(False))
    ctrl = irb140.Controller.ctc(model, 100.0) if kind.startswith("ctc") else irb140.Controller.pid(model)
    res = irb140.simulate(traj, ctrl, rate_hz=1000, substeps=2)
    v = head.split()
    assert res.total["pos_max"] == float.fromhex(v[0]) and res.total["pos_rms"] == float.fromhex(v[1])
    assert res.total["energy_abs"] == float.fromhex(v[2])
    assert (res.limit_hits, res.steps) == (int(v[3]), int(v[4]))
    assert np.array_equal(res.q_final, unhex(qf))
    assert [_fnv(res.q), _fnv(res.tau), _fnv(res.pos_err)] == [int(x) for x in hashes.split()]


def test_drive_frames(c_reference):
    cases = [("command", (3, 0x000F, -1.5, 171)), ("command", (6, 0x0006, 999.99994, 0)),
             ("feedback", (1, 0x0237, -123456, 98765, 12.3456, 7, 0)), ("feedback", (6, 0x4237, 2**31 - 1, -10**8, -1000.0, 255, 0x11))]
    lines = c_reference([f"{k} " + " ".join(str(x) for x in args) for k, args in cases])
    for (kind, args), line in zip(cases, lines):
        f = irb140.drive.encode_command(*args) if kind == "command" else irb140.drive.encode_feedback(*args)
        v = [int(x) for x in line.split()]
        assert (f.id, len(f), f.flags) == tuple(v[:3])
        assert list(f.data) == v[3:]
