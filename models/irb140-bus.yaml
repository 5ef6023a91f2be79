# The arm's CANopen network (loader: lib/include/irb140/drive/bus_file.h): the buses, the nodes
# on each, and what a CiA 301/402 master downloads to every drive before its loop. Values are
# CiA 301 / CiA 402 objects; indexes in hex.
format: irb140-bus/1
master:
  node_id: 127
  heartbeat_ms: 20            # the master's heartbeat (0x77F), consumed by every drive
  boot_timeout_ms: 2000       # wait for each node's boot-up after reset communication
  sdo_timeout_ms: 100         # per SDO transfer
  heartbeat_timeout_ms: 300   # a drive's heartbeat missing this long: quick stop, FAULT
buses:                        # a SocketCAN interface or a user-space bus (docs/can-bus.md)
  # Two drives per 1 Mbit/s bus: their TPDO1 + TPDO2 + RPDO1 every 1 kHz cycle take 325 bit
  # times each with worst-case bit stuffing; with SYNC and the heartbeats the worst cycle of a
  # bus is about 0.9 ms (irb140-rt prints it), three drives would not fit.
  - {name: A, spec: "udp://239.255.40.1:47000", bitrate: 1000000, nodes: [1, 2]}
  - {name: B, spec: "udp://239.255.40.1:47001", bitrate: 1000000, nodes: [3, 4]}
  - {name: C, spec: "udp://239.255.40.1:47002", bitrate: 1000000, nodes: [5, 6]}
sync:
  period_us: 1000             # 0x1006; the executive's --rate overrides it
  counter_overflow: 12        # 0x1019: SYNC counter 1..12 (0 = empty SYNC)
drives:                       # every node; joint i = node i
  device_type: 0x00020192     # checked: 0x1000
  vendor_id: 0x00000000       # checked: 0x1018.1
  product_code: 0x00000140    # checked: 0x1018.2
  revision_major: 1           # checked: the high 16 bits of 0x1018.3
  mode: CST                   # 0x6060: CST, CSP or CSV
  heartbeat_ms: 100           # 0x1017
  master_timeout_ms: 100      # 0x1016.1 = (127 << 16) | this
  abort_connection_option: 3  # 0x6007: quick stop on the master's heartbeat loss
  quick_stop_option: 2        # 0x605A: slow down on the quick-stop ramp
  fault_reaction_option: 0    # 0x605E: disable drive function, brake
  following_error_window: 0xFFFFFFFF   # 0x6065, increments (0xFFFFFFFF: off)
  following_error_timeout_ms: 10       # 0x6066
  rpdo:                       # by mode; entries index:sub:bits
    CST: [{cob: 0x200, transmission: 255, map: ["6040:0:16", "6071:0:16"]}]
    CSP: [{cob: 0x200, transmission: 255, map: ["6040:0:16", "607A:0:32", "60B2:0:16"]}]
    CSV: [{cob: 0x200, transmission: 255, map: ["6040:0:16", "60FF:0:32", "60B2:0:16"]}]
  tpdo:                       # cob: + node id; every SYNC: the controller needs q and q̇ of this
    - {cob: 0x180, transmission: 1, map: ["6041:0:16", "6064:0:32", "6077:0:16"]}  # instant
    - {cob: 0x280, transmission: 1, map: ["606C:0:32"]}
