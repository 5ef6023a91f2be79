#!/usr/bin/env python3
"""Every ctest gate can fail (ctest ctest_gates; run by `make test` and CI).

ctest ignores a test's exit status when PASS_REGULAR_EXPRESSION is set: the test passes as soon
as the text appears, even if the program printed it and then failed its check. So a test with a
PASS_REGULAR_EXPRESSION is accepted only when
  1. it also has a FAIL_REGULAR_EXPRESSION that matches the failure's output, or
  2. it is in ALLOWED below with exactly that pass expression: its text is printed only on
     success. That is one of
       - a marker printed after every check passed ("PASS" as a script's last line, "all checks
         passed"), the script or program exiting before it on any failure;
       - the result itself (a pose, a table, help text), printed only once it was computed, and
         compared with an independent expected value;
       - the refusal under test (an error message printed only when the input is refused).
     Each entry says why. An entry that names the expression pins it (changing the test's
     expression needs the entry changed too); None is for the results, whose expected values
     the test's own expression states.
A test without a pass expression is gated by its exit status (and WILL_FAIL / SKIP_RETURN_CODE).

Usage: check-ctest-gates.py BUILD_DIR   (runs `ctest --test-dir BUILD_DIR --show-only=json-v1`)
Exit status 0 when every test is gated, 1 listing the others, 2 on a usage or ctest error.
"""
import json
import re
import subprocess
import sys

SCRIPT_PASS = "the script prints PASS as its last line; every failed check exits 1 before it"
RESULT = "the computed result, printed only once computed; the expected value is independent"
REFUSAL = "the refusal message, printed only when the input is refused"

# test name (regular expression, whole name) -> (pass expressions, why they are success-only)
ALLOWED = {
    r"package_downstream": (["package test passed"],
                            "cmake/test-downstream/run.cmake ends with it; any failed step is a FATAL_ERROR before"),
    r"rt_thesis_(ctc|pid)_(lockstep|realtime)(_wake_early)?": (["PASS"], "rt/tests/system_run.sh: " + SCRIPT_PASS),
    r"rt_commands": (["PASS"], "rt/tests/commands.sh: " + SCRIPT_PASS),
    r"rt_drops_root": (["PASS"], "rt/tests/drop_root.sh: " + SCRIPT_PASS),
    r"rt_cpu_placement": (["PASS"], "rt/tests/cpu_placement.sh: " + SCRIPT_PASS),
    r"rt_trace_wakeup_analysis": (["PASS"], "rt/tests/trace_wakeup_test.sh prints PASS only when no check failed"),
    r"fault_.*": (["PASS"], "rt/tests/fault_*.sh (fault_lib.sh): " + SCRIPT_PASS),
    r"rt_refuses_rate_over_busload_message": (
        ["error: --rate 4000 Hz does not fit CAN FD 1/5 Mbit/s.*at most 10[0-9][0-9] Hz"], REFUSAL),
    r"rt_wake_early_bound": ([r"--wake-early 500 us is half the period \(1000 us\) or more"], REFUSAL),
    r"rt_bad_option": (["--omega: 'nan' is not a number"], REFUSAL),
    r"plant_bad_heartbeat_floor": (["--heartbeat-floor: '70000' is not 1..65535 ms"], REFUSAL),
    r"ident\.bad-.*": (None, "the test's shell prints no-model-written-ok only when identify failed and wrote no "
                             "model; the expression ends with it"),
    r"ident\.payload-(0\.5|3|6)kg(-identified-arm)?": (None, "the test's shell prints payload-file-ok only after irb140-ident payload "
                                          "exited 0 (every error within --max-sigma 3) and wrote a non-empty file; "
                                          "the expression also bounds the printed 3-sigma intervals"),
    r"ident\.payload-unexcited": (None, "the test's shell prints no-payload-written-ok only when irb140-ident payload "
                                        "failed and wrote no file; the expression ends with it"),
    r"rt_payload_bad_file": (["irb140-rt: cannot add payload '.*joint1-only.yaml': .*joint1-only.yaml:4:1: name: "
                              "unknown key 'name'"], REFUSAL),
    r"irb140-sim\.profile-without-drives": (["--profile needs --drives FILE"], REFUSAL),
    r"irb140-sim\.bad-payload": (["cannot add payload '.*joint1-only.yaml': .*joint1-only.yaml:4:1: name: unknown key "
                                  "'name'"], REFUSAL),
    r"ident\.excite": (["irb140-ident excite: .*condition number"],
                       "irb140-ident excite's last line, after the written program passed the trajectory check"),
    r"ident\.prior-realistic": (["armature 1.671"], "irb140-ident prior's line after the model was written; "
                                                    "1.671 = N^2 J_r of the drive file"),
    r"ident\.identify-realistic": (
        [r"equations kept \(joints: [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+ [1-9][0-9]+\)"
         r".*model written.*model-file-ok"],
        "the test's shell prints model-file-ok only after identify exited 0 and the model file is not empty"),
    r"kin_fk_home": (None, RESULT + " (home pose of the DH table)"),
    r"kin_fk_thesis_robotstudio_test1": (None, RESULT + " (the thesis' MATLAB output for RobotStudio test 1)"),
    r"kin_ik_test3": (None, RESULT + " (the thesis' wrist-flip solution of test 3)"),
    r"kin_jacobian": (None, "the Jacobian tables' headers, printed only once both were computed"),
    r"kin_ik_unreachable_message": (["out of reach"], REFUSAL),
    r"kin_bad_number_message": (["joint 3: 'abc' is not a number"], REFUSAL),
    r"kin_demo": (["all checks passed"], "irb140-kin demo prints it, or SOME CHECKS FAILED, as its last line"),
    r"irb140-sim\.help": (["Examples:"], "the help text is the result"),
    r"irb140-sim\.search": (["best 1: "], "irb140-sim prints the best candidate only when one stayed within limits"),
    r"top_help": (["--json"], "the help text is the result"),
    r"top_json_idle": (None, RESULT + " (the JSON of a run with no traffic)"),
}


def properties(test):
    return {p["name"]: p["value"] for p in test.get("properties", [])}


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    try:
        out = subprocess.run(["ctest", "--test-dir", argv[1], "--show-only=json-v1"], check=True,
                             capture_output=True, text=True).stdout
        tests = json.loads(out)["tests"]
    except (OSError, subprocess.CalledProcessError, ValueError, KeyError) as e:
        print(f"check-ctest-gates: cannot list the tests of {argv[1]}: {e}", file=sys.stderr)
        return 2
    bad, gated = [], 0
    for t in tests:
        p = properties(t)
        pass_re = p.get("PASS_REGULAR_EXPRESSION")
        if not pass_re:
            continue
        gated += 1
        if p.get("FAIL_REGULAR_EXPRESSION"):
            continue
        entry = next((v for k, v in ALLOWED.items() if re.fullmatch(k, t["name"])), None)
        if entry is None:
            bad.append(f"{t['name']}: PASS_REGULAR_EXPRESSION {pass_re} without FAIL_REGULAR_EXPRESSION "
                       "(ctest ignores the exit status): add one, drop the pass expression, or, if the text is "
                       "printed only on success, list it in ALLOWED with why")
        elif entry[0] is not None and list(pass_re) != entry[0]:
            bad.append(f"{t['name']}: PASS_REGULAR_EXPRESSION {pass_re} is not the one ALLOWED lists "
                       f"({entry[0]}: {entry[1]})")
    for b in bad:
        print("check-ctest-gates: " + b)
    print(f"check-ctest-gates: {len(tests)} tests, {gated} with a pass expression, {len(bad)} not gated")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
