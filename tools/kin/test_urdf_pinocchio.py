#!/usr/bin/env python3
"""ctest: `irb140-kin urdf` loaded with Pinocchio agrees with the library.

For several models (the reference IRB 140, with a tool length, with a payload, the 2-link
arm) write the URDF, build a Pinocchio model from it, and compare RNEA, the mass matrix and
the TCP pose with the library's values (urdf-reference) at 100 random states, to 1e-9.
Usage: test_urdf_pinocchio.py IRB140_KIN URDF_REFERENCE MODELS_DIR WORK_DIR
"""
import os
import subprocess
import sys

import numpy as np
import pinocchio as pin

kin, ref, models, work = sys.argv[1:5]
TOL = 1e-9
rng = np.random.default_rng(140)
payload_model = os.path.join(work, "irb140-payload.yaml")
with open(os.path.join(models, "irb140.yaml")) as src, open(payload_model, "w") as dst:
    text = src.read().replace("tool_length: 0.0 ", "tool_length: 0.1 ")
    dst.write(text.replace("links:\n", "payload:\n  mass: 1.5\n  com: [0.01, -0.02, 0.05]\n"
                           "  inertia: {xx: 0.004, yy: 0.003, zz: 0.002, yz: 0.0003, xz: -0.0002, xy: 0.0001}\nlinks:\n", 1))
cases = [("reference", [], "-", None),
         ("irb140.yaml, tool 0.12", ["--model", os.path.join(models, "irb140.yaml"), "--tool-length", "0.12"],
          os.path.join(models, "irb140.yaml"), "0.12"),
         ("payload and tool", ["--model", payload_model], payload_model, None),
         ("two_link", ["--model", os.path.join(models, "two_link.yaml")], os.path.join(models, "two_link.yaml"), None)]
worst = {"rnea": 0.0, "M": 0.0, "fk": 0.0}
failures = []
for name, kin_args, ref_model, tool in cases:
    urdf = os.path.join(work, "test-" + "".join(c if c.isalnum() else "_" for c in name) + ".urdf")
    subprocess.run([kin] + kin_args + ["urdf", urdf], check=True)
    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    n = model.nq
    # URDF has no gravity: the model's is in the header comment.
    head = open(urdf).read(2000)
    g = head.split("gravity (base frame):")[1].split("m/s^2")[0].split()
    model.gravity.linear = np.array([float(x) for x in g])
    tcp = model.getFrameId("tcp")
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    check_limits = all(np.isfinite(lo)) and all(lo < hi) and all(model.effortLimit > 0) and all(model.velocityLimit > 0)
    if not check_limits:
        failures.append(f"{name}: joint limits missing in the URDF")
    states = []
    for _ in range(100):
        q = rng.uniform(lo, hi)
        qd = rng.uniform(-1, 1, n) * model.velocityLimit
        qdd = rng.uniform(-10, 10, n)
        states.append((q, qd, qdd))
    stdin = "\n".join(" ".join(repr(float(v)) for v in np.concatenate(s)) for s in states) + "\n"
    args = [ref, ref_model] + ([tool] if tool else [])
    out = subprocess.run(args, input=stdin, capture_output=True, text=True, check=True).stdout.split("\n")
    for (q, qd, qdd), line in zip(states, out):
        v = np.array([float(x) for x in line.split()])
        tau_lib, M_lib, pose_lib = v[:n], v[n:n + n * n].reshape(n, n), v[n + n * n:]
        tau = pin.rnea(model, data, q, qd, qdd)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        pin.framesForwardKinematics(model, data, q)
        T = data.oMf[tcp]
        quat = pin.Quaternion(T.rotation)  # x y z w
        pose = np.array([*T.translation, quat.w, quat.x, quat.y, quat.z])
        if np.dot(pose[3:], pose_lib[3:]) < 0:
            pose[3:] = -pose[3:]
        e = {"rnea": np.max(np.abs(tau - tau_lib)), "M": np.max(np.abs(M - M_lib)), "fk": np.max(np.abs(pose - pose_lib))}
        for k in e:
            worst[k] = max(worst[k], e[k])
            if e[k] > TOL:
                failures.append(f"{name}: {k} differs by {e[k]:.3g} at q = {q}")
    if len(out) < 100:
        failures.append(f"{name}: only {len(out)} reference lines")
    print(f"{name}: {n} joints, {model.nframes} frames, checked at 100 states")
print("largest differences: " + ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
if failures:
    print("FAILED:\n  " + "\n  ".join(failures[:20]))
    sys.exit(1)
