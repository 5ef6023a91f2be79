"""What the package promises beyond single values: closed forms and physical laws on the
bindings' results, batches equal to loops, pickling (for Dask), the stubs, the drive frames
against cantools with the project's DBC (a second implementation of the protocol)."""
import ast
import os
import pickle

import numpy as np
import pytest

import irb140
from conftest import need_module, random_states


def test_home_pose_closed_form(model, data):
    # DH table of the reference: q = 0 puts the TCP at (0.515, 0, 0.712), tool along x0.
    H = irb140.fk(model, data, np.zeros(6))
    assert np.allclose(H[:3, 3], [0.515, 0.0, 0.712], atol=1e-12)
    assert np.allclose(irb140.fk_pose(model, data, np.zeros(6))[3:], [np.sqrt(0.5), 0, np.sqrt(0.5), 0], atol=1e-12)
    frames = data.frames(model)
    assert frames.shape == (7, 4, 4) and np.array_equal(frames[0], np.eye(4))


def test_equation_of_motion_identities(model, data):
    q, qd, qdd = random_states(model, 50, seed=11)
    M = irb140.crba(model, data, q)
    g = irb140.gravity(model, data, q)
    c = irb140.coriolis(model, data, q, qd)
    tau = irb140.rnea(model, data, q, qd, qdd)
    assert np.allclose(tau, np.einsum("nij,nj->ni", M, qdd) + c + g, rtol=1e-10, atol=1e-9)
    assert np.allclose(M, np.transpose(M, (0, 2, 1)), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    assert np.allclose(irb140.aba(model, data, q, qd, tau), qdd, atol=1e-8)
    Y = irb140.regressor(model, data, q, qd, qdd)
    assert np.allclose(Y @ model.parameters(), tau, atol=1e-9)
    e = irb140.energy(model, data, q, qd)
    assert np.allclose(e[:, 0], 0.5 * np.einsum("ni,nij,nj->n", qd, M, qd), rtol=1e-12)


def test_jacobian_is_the_derivative_of_fk(model, data):
    q = random_states(model, 1, seed=5)[0][0]
    J = irb140.jacobian(model, data, q)
    h = 1e-7
    for i in range(6):
        dq = np.zeros(6)
        dq[i] = h
        dp = (irb140.fk(model, data, q + dq)[:3, 3] - irb140.fk(model, data, q - dq)[:3, 3]) / (2 * h)
        assert np.allclose(J[:3, i], dp, atol=1e-7)


def test_ik_solutions_reproduce_the_pose(model, data):
    q = random_states(model, 1, seed=9)[0][0]
    H = irb140.fk(model, data, q)
    sols = irb140.ik(model, H, polish=True)
    # the same joint angles up to 2π (axes 4 and 6 turn more than a turn: representatives nearest 0)
    assert 1 <= len(sols) <= 8 and any(np.allclose(np.angle(np.exp(1j * (s.q - q))), 0, atol=1e-9) for s in sols)
    for s in sols:
        assert np.allclose(irb140.fk(model, data, s.q), H, atol=1e-9) and s.within_limits
    near = irb140.ik_nearest(model, H, q)
    assert np.allclose(near.q, q, atol=1e-9)
    assert irb140.ik_configuration(model, q).label == near.label


def test_pickle_round_trips(model):
    prog = irb140.Program.thesis(False)
    traj = irb140.Trajectory(model, prog)
    ctrl = irb140.Controller.pid(model)
    ctrl.kp = ctrl.kp * 2
    for obj in (model, prog, ctrl):
        assert pickle.loads(pickle.dumps(obj)).__getstate__() == obj.__getstate__()
    again = pickle.loads(pickle.dumps(traj))
    assert again.duration == traj.duration and np.array_equal(again.sample(3.3)["q"], traj.sample(3.3)["q"])


def test_time_optimal_trajectory_pickles_with_its_profiles(model, source_dir):
    """`speed: max` moves carry tables (timing.h) the segments point into: a pickled copy,
    sampled after the original is gone, gives the same reference; each move stops at rest."""
    prog = irb140.Program.load(os.path.join(source_dir, "trajectories", "thesis_max.yaml"))
    traj = irb140.Trajectory(model, prog)
    assert traj.duration < 20.0 / 3.0  # the thesis' 20 s, 2 s per move, at the arm's limits
    t = np.linspace(0.0, traj.duration, 997)
    ref = traj.sample(t)["q"]
    data = pickle.dumps(traj)
    del traj
    again = pickle.loads(data)
    assert np.array_equal(again.sample(t)["q"], ref)
    ends = np.array([s["t0"] + s["T"] for s in again.segments]) * (1.0 - 1e-12)
    assert np.allclose(again.sample(ends)["qd"], 0.0, atol=1e-3)


def test_model_dict_and_file_round_trip(model, tmp_path):
    path = str(tmp_path / "m.yaml")
    model.save(path)
    assert irb140.Model.load(path) == model
    d = model.to_dict()
    assert d["dof"] == 6 and len(d["links"]) == 6 and d["links"][1]["mass"] > 0
    heavier = model.with_changes(payload={"mass": 2.0, "com": [0, 0, 0.05], "inertia": [1e-3] * 3 + [0] * 3})
    assert heavier.to_dict()["payload"]["mass"] == 2.0 and model.to_dict()["payload"]["mass"] == 0.0


def test_trajectory_sampling(model):
    traj = irb140.Trajectory(model, irb140.Program.thesis(True))
    assert len(traj) == 11 and traj.duration == pytest.approx(20.0)
    s = traj.sample(np.array([0.0, traj.duration]))
    assert np.allclose(s["qd"], 0.0, atol=1e-12) and np.allclose(s["q"][0], 0.0, atol=1e-12)
    one = traj.sample(1.0)
    assert isinstance(one["segment"], int) and one["q"].shape == (6,)


def test_simulation_arrays_and_table_agree(model):
    traj = irb140.Trajectory(model, irb140.Program.thesis(False))
    res = irb140.simulate(traj, irb140.Controller.ctc(model, 100.0))
    assert res.ok and res.t.shape == (res.steps,) and res.q.shape == (res.steps, 6)
    assert res.total["pos_max"] == res.pos_err.max()
    moves = res.moves
    assert [m["name"] for m in moves] == [s["name"] for s in traj.segments]
    assert max(m["pos_max"] for m in moves) == res.total["pos_max"]
    assert res.total["pos_max"] < 3.5e-6  # the thesis target of CTC ω = 100 (docs/results.md: 2.8 µm)
    quick = irb140.simulate(traj, irb140.Controller.ctc(model, 100.0), record=False)
    assert not quick.recorded and quick.total["pos_max"] == res.total["pos_max"]
    with pytest.raises(irb140.StateError):
        quick.q


def test_drive_frames_against_cantools(source_dir):
    cantools = need_module("cantools")
    db = cantools.database.load_file(os.path.join(source_dir, "tools", "dbc", "irb140.dbc"))
    rng = np.random.default_rng(1)
    for k in range(200):
        node = 1 + k % 6
        cur = float(rng.uniform(-1000, 1000))
        f = irb140.drive.encode_command(node, 0x000F, cur, k % 256)
        sig = db.get_message_by_frame_id(f.id).decode(f.data, scaling=True)
        assert f.fd and f.id == 0x200 + node and sig["ControlWord"] == 0x000F and sig["SyncCounter"] == k % 256
        assert abs(sig["TargetCurrent"] - cur) <= 0.5e-4 + 1e-12
        assert irb140.drive.decode_command(f)["current"] == pytest.approx(sig["TargetCurrent"], abs=1e-12)
        pos, vel = int(rng.integers(-2**31 + 1, 2**31)), int(rng.integers(-10**8, 10**8))
        fb = irb140.drive.encode_feedback(node, 0x0237, pos, vel, cur, 5, 0)
        s2 = db.get_message_by_frame_id(fb.id).decode(fb.data)
        assert (s2["Position"], s2["Velocity"], s2["StatusWord"]) == (pos, vel, 0x0237)
        back = irb140.drive.decode_feedback(fb)
        assert (back["node"], back["position"], back["velocity"]) == (node, pos, vel)
    assert irb140.drive.decode_sync(irb140.drive.encode_sync(42)) == 42
    assert irb140.drive.decode_heartbeat(irb140.drive.encode_heartbeat(3, irb140.drive.NMT_OPERATIONAL)) == (3, 5)


def test_stubs_cover_the_extension():
    folder = os.path.dirname(irb140.__file__)
    for stub, module in (("_core.pyi", irb140._core), ("drive.pyi", irb140.drive)):
        path = os.path.join(folder, stub)
        assert os.path.exists(path), f"{stub} missing"
        tree = ast.parse(open(path, encoding="utf-8").read())
        names = {n.name for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
        names |= {t.id for n in ast.walk(tree) if isinstance(n, ast.AnnAssign) for t in [n.target]
                  if isinstance(t, ast.Name)}
        public = {n for n in dir(module) if not n.startswith("_") and callable(getattr(module, n))
                  and not isinstance(getattr(module, n), type(os))}
        missing = {n for n in public - names if not issubclass(getattr(module, n), BaseException)
                   if isinstance(getattr(module, n), type)} | {n for n in public - names
                                                              if not isinstance(getattr(module, n), type)}
        assert not missing, f"{stub} lacks {sorted(missing)}"
    assert os.path.exists(os.path.join(folder, "py.typed"))
