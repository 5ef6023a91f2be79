#!/usr/bin/env python3
"""ctest: lcm-spy (irb140-spy-gui) comes up headless under Xvfb with the project's types and
stays free of errors through a live short run; a screenshot is kept as a build artifact.

Checks: lcm-spy reports as many LCM types found as there are .lcm files (the jar loaded),
prints no exception or error while the run's traffic is decoded, is still running at the end,
and the screenshot is a real picture (ImageMagick's identify counts its colours).
Usage: test_spy_xvfb.py SPY_GUI JAR SHORT_RUN BUILD_DIR MODELS_DIR BUS_PORT LCM_PORT N_TYPES SCREENSHOT
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

spy, jar, short_run, build, models, bus_port, lcm_port, n_types, shot = sys.argv[1:10]
url = f"udpm://239.255.76.67:{lcm_port}?ttl=0"
log = tempfile.NamedTemporaryFile(mode="w+", suffix=".log", delete=False)


def start_xvfb():
    """Xvfb on a display of this test's own (from the LCM port), the next one if taken."""
    base = 700 + int(lcm_port) % 100
    for n in range(base, base + 20):
        if os.path.exists(f"/tmp/.X{n}-lock"):
            continue
        x = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "1024x640x24", "-nolisten", "tcp"],
                             stderr=subprocess.DEVNULL)
        for _ in range(100):
            if x.poll() is not None or os.path.exists(f"/tmp/.X11-unix/X{n}"):
                break
            time.sleep(0.1)
        if x.poll() is None:
            time.sleep(0.3)
            if x.poll() is None:
                return x, f":{n}"
    sys.exit("cannot start Xvfb")


xvfb, display = start_xvfb()
env = dict(os.environ, DISPLAY=display)
gui = None
failures = []
try:
    gui = subprocess.Popen([spy, "--lcm", url, "--jar", jar], stdout=log, stderr=subprocess.STDOUT, env=env)
    found = None
    deadline = time.time() + 60
    while time.time() < deadline and found is None and gui.poll() is None:
        time.sleep(0.2)
        m = re.search(r"Found (\d+) LCM types", open(log.name).read())
        found = int(m.group(1)) if m else None
    if found != int(n_types):
        failures.append(f"lcm-spy found {found} LCM types, expected {n_types}")
    time.sleep(1.0)
    try:
        subprocess.run(["nice", "-n", "5", short_run, build, models, bus_port, lcm_port, "--",
                        "--telemetry-every", "10"], check=True, timeout=120)
    except (subprocess.CalledProcessError, subprocess.TimeoutExpired) as e:
        failures.append(f"the short run that feeds lcm-spy failed: {e}")
    time.sleep(1.5)
    if gui.poll() is not None:
        failures.append(f"lcm-spy exited ({gui.returncode}) during the run")
    if shutil.which("import"):
        for attempt in range(3):  # a busy machine can make the first grab fail
            if xvfb.poll() is not None:
                failures.append(f"Xvfb {display} exited ({xvfb.returncode})")
                break
            if subprocess.run(["import", "-window", "root", shot], env=env, timeout=30).returncode == 0:
                break
            time.sleep(1.0)
        colours = subprocess.run(["identify", "-format", "%k", shot], capture_output=True, text=True).stdout \
            if os.path.isfile(shot) else "no file"
        if not colours.isdigit() or int(colours) < 8:
            failures.append(f"screenshot has {colours!r} colours")
        else:
            print(f"screenshot {shot}: {colours} colours")
finally:
    if gui and gui.poll() is None:
        gui.terminate()
        try:
            gui.wait(10)
        except subprocess.TimeoutExpired:
            gui.kill()
    xvfb.terminate()
    xvfb.wait(10)
out = open(log.name).read()
os.unlink(log.name)
bad = [l for l in out.splitlines() if re.search(r"exception|error|undecodable|could not", l, re.I)]
if bad:
    failures.append("lcm-spy printed:\n    " + "\n    ".join(bad[:20]))
print(out[:2000])
if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("lcm-spy came up with the irb140 types and ran through the run without errors")
