#!/usr/bin/env python3
"""The CiA 402 drive's EDS (models/irb140-drive.eds, written by irb140-plant --export-eds).

(a) The committed file equals a fresh export (the EDS is generated, never edited by hand).
(b) python-canopen's canopen.import_od, an independent CiA 306 reader, loads it, and the
    objects a CiA 402 master relies on are there with CiA 402's data types and PDO
    directions: 0x6040 (UNSIGNED16, RPDO), 0x6041 (UNSIGNED16, TPDO), 0x6060/0x6061
    (INTEGER8), 0x6064/0x606C (INTEGER32, TPDO), 0x6071/0x6077 (INTEGER16), 0x607A, 0x60FF,
    0x60B1 (INTEGER32), 0x60B2 (INTEGER16), 0x60C2 (RECORD), 0x608F/0x6091 (ARRAY), 0x6065,
    0x6066, 0x6007, 0x605A, 0x605E, 0x6076, 0x6502 (CSP, CSV, CST bits 7..9); the
    communication objects of CiA 301; and 0x1000/0x1018 equal to models/irb140-bus.yaml's
    drives (read with PyYAML: the bus file is the master's reference).
Exit status 0 when every check passed.
"""
import argparse
import filecmp
import os
import subprocess
import sys
import tempfile

import canopen
import yaml
from canopen.objectdictionary import ODArray, ODRecord, datatypes

results = {"passed": 0, "failed": 0}


def check(what, got, want):
    if got == want:
        results["passed"] += 1
    else:
        results["failed"] += 1
        print(f"FAIL {what}: got {got!r}, want {want!r}")


# index: (data type, TPDO-mappable direction "t", "r" or "")
PROFILE = {
    0x6007: (datatypes.INTEGER16, ""), 0x603F: (datatypes.UNSIGNED16, "t"),
    0x6040: (datatypes.UNSIGNED16, "r"), 0x6041: (datatypes.UNSIGNED16, "t"),
    0x605A: (datatypes.INTEGER16, ""), 0x605E: (datatypes.INTEGER16, ""),
    0x6060: (datatypes.INTEGER8, "r"), 0x6061: (datatypes.INTEGER8, "t"),
    0x6064: (datatypes.INTEGER32, "t"), 0x6065: (datatypes.UNSIGNED32, ""),
    0x6066: (datatypes.UNSIGNED16, ""), 0x606C: (datatypes.INTEGER32, "t"),
    0x6071: (datatypes.INTEGER16, "r"), 0x6076: (datatypes.UNSIGNED32, ""),
    0x6077: (datatypes.INTEGER16, "t"), 0x607A: (datatypes.INTEGER32, "r"),
    0x60B1: (datatypes.INTEGER32, "r"), 0x60B2: (datatypes.INTEGER16, "r"),
    0x60FF: (datatypes.INTEGER32, "r"), 0x6502: (datatypes.UNSIGNED32, ""),
}
COMM = [0x1000, 0x1001, 0x1003, 0x1005, 0x1006, 0x1008, 0x1014, 0x1015, 0x1016, 0x1017, 0x1018, 0x1019]
COMM += [0x1400 + i for i in range(4)] + [0x1600 + i for i in range(4)]
COMM += [0x1800 + i for i in range(4)] + [0x1A00 + i for i in range(4)]


def check_fresh(plant, committed):
    with tempfile.TemporaryDirectory() as d:
        fresh = os.path.join(d, "drive.eds")
        subprocess.run([plant, "--export-eds", fresh], check=True)
        same = filecmp.cmp(fresh, committed, shallow=False)
        check("committed EDS equals a fresh export (regenerate: irb140-plant --export-eds)", same, True)


def check_profile(od):
    for index, (dtype, pdo) in PROFILE.items():
        var = od.get(index)
        check(f"0x{index:04X} present", var is not None, True)
        if var is None:
            continue
        check(f"0x{index:04X} data type", var.data_type, dtype)
        if pdo:
            check(f"0x{index:04X} PDO mappable", var.pdo_mappable, True)
        if pdo == "t":
            check(f"0x{index:04X} readable", var.readable, True)
        if pdo == "r":
            check(f"0x{index:04X} writable", var.writable, True)
    for index in (0x608F, 0x6091):
        check(f"0x{index:04X} is an ARRAY", isinstance(od.get(index), ODArray), True)
    check("0x60C2 is a RECORD", isinstance(od.get(0x60C2), ODRecord), True)
    modes = od[0x6502].default
    check("0x6502 supports CSP, CSV, CST (bits 7, 8, 9)", modes & 0x380, 0x380)


def check_comm(od, bus):
    for index in COMM:
        check(f"0x{index:04X} present", index in od, True)
    drives = bus["drives"]
    check("0x1000 device type = the bus file's", od[0x1000].default, drives["device_type"])
    check("0x1000 is CiA 402 servo", od[0x1000].default, 0x00020192)
    ident = od[0x1018]
    check("0x1018.1 vendor", ident[1].default, drives["vendor_id"])
    check("0x1018.2 product", ident[2].default, drives["product_code"])
    check("0x1018.3 revision major", ident[3].default >> 16, drives["revision_major"])
    check("0x1008 is a VISIBLE_STRING", od[0x1008].data_type, datatypes.VISIBLE_STRING)
    check("0x1008 needs a segmented SDO (> 4 bytes)", len(od[0x1008].default) > 4, True)
    check("0x1017 = the bus file's heartbeat", od[0x1017].default, drives["heartbeat_ms"])
    check("0x6060 = the bus file's mode", od[0x6060].default, {"CST": 10, "CSP": 8, "CSV": 9}[drives["mode"]])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plant", required=True)
    ap.add_argument("--eds", required=True)
    ap.add_argument("--bus-file", required=True)
    a = ap.parse_args()
    check_fresh(a.plant, a.eds)
    od = canopen.import_od(a.eds, node_id=1)
    with open(a.bus_file) as f:
        bus = yaml.safe_load(f)
    check_profile(od)
    check_comm(od, bus)
    print(f"plant_eds: {results['passed']} checks passed, {results['failed']} failed")
    return 1 if results["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
