if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# The real-time control executive irb140-rt (docs/executive.md).
add_library(irb140_rt_core STATIC lifecycle.c timing_stats.c rt_setup.c drive_bus.c executive.c rt_loop.c
            rt_summary.c pdo_map.c canopen_master.c canopen_config.c drive_bus_canopen.c canopen_setup.c
            exec_feedforward.c)
target_include_directories(irb140_rt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irb140_rt_core PUBLIC irb140 Threads::Threads m)

add_library(irb140_rt_lcm STATIC lcm_bridge.c)
target_link_libraries(irb140_rt_lcm PUBLIC irb140_rt_core irb140_lcm)

add_executable(irb140-rt main.c rt_options.c)
target_link_libraries(irb140-rt PRIVATE irb140_rt_lcm irb140::cli)
set_target_properties(irb140-rt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/rt)

# The same executive with an allocation counter on the loop thread (not under ASan, which
# owns the allocator): the test below asserts the loop allocates nothing after start.
if(NOT IRB140_SANITIZE)
  add_executable(irb140-rt-alloccheck main.c rt_options.c alloc_count.c)
  target_link_libraries(irb140-rt-alloccheck PRIVATE irb140_rt_lcm irb140::cli)
  set_target_properties(irb140-rt-alloccheck PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/rt)
endif()

add_executable(switch_check tests/switch_check.c)
target_link_libraries(switch_check PRIVATE irb140_lcm m)

add_executable(irb140-cmd cmd_main.c)
target_link_libraries(irb140-cmd PRIVATE irb140_lcm irb140::cli m)
set_target_properties(irb140-cmd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/rt)

if(IRB140_BUILD_TESTS)
  # Unit tests of the executive's parts (CMocka, with the library's tests/testutil.h)
  foreach(name test_rt_lifecycle test_rt_timing_stats test_rt_pdo_map)
    add_executable(${name} tests/${name}.c)
    target_link_libraries(${name} PRIVATE irb140_testutil irb140_rt_core)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
  endforeach()

  # Whole-system runs: irb140-plant and irb140-rt as separate processes, each test on its own
  # user-space bus port and LCM port so that ctest -j works. Thresholds catch real regressions
  # (a sign error in C q̇ gives hundreds of µm; see docs/results.md for the measured figures).
  set(sys ${CMAKE_CURRENT_SOURCE_DIR}/tests/system_run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  # The former private drive protocol, while it is retired: the one run that keeps it honest.
  add_test(NAME rt_thesis_ctc_lockstep_private_protocol
    COMMAND ${sys} 47401 7901 3.3 "--lockstep --private-protocol" -- --lockstep --private-protocol)
  # Real time on a shared machine, on the built-in CANopen network (three buses: the groups
  # 239.255.40.1-3 on one port): run alone, ask for SCHED_FIFO (refused → a warning), and
  # allow the scheduler's pauses more time before the drives' SYNC watchdog (EMCY 8100h; CiA
  # 301's default 1.5 x 1006h = 1.5 ms trips on any such pause) and the executive's feedback
  # watchdog trip. The plant's periods are locked to SYNC: a real-time run gives about the
  # lockstep figure (2.769 um CTC) when nothing is late; the machine's hiccups short of a stall
  # (late wake-ups, frames carried forward) gave up to 23.7 um here; the bound allows 2x that
  # (a stale state used as is gives 400-830 um, a sign error in C q̇ hundreds). A machine stall
  # makes a run inconclusive (stall.sh: ctest "Skipped").
  add_test(NAME rt_thesis_ctc_realtime COMMAND ${sys} 47403 7903 50 "--sync-timeout 500" -- --priority 80 --missing-limit 20)
  # the same with the spin before each deadline (system_run.sh: no cycle starts before its deadline)
  add_test(NAME rt_thesis_ctc_realtime_wake_early COMMAND ${sys} 47409 7909 50 "--sync-timeout 500" -- --priority 80 --missing-limit 20 --wake-early 50)
  # (PID runs in lockstep only: in real time it would check nothing the CTC runs do not)
  set_tests_properties(rt_thesis_ctc_realtime rt_thesis_ctc_realtime_wake_early PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:" SKIP_RETURN_CODE 77
    LABELS realtime)
  set_tests_properties(rt_thesis_ctc_lockstep_private_protocol PROPERTIES
    PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:" LABELS system)
  # Lockstep on the CANopen network of models/irb140-bus.yaml (the executive as the CiA 301/402
  # master, the plant's drives as CiA 402 slaves, three user-space buses): CST + CTC gives
  # 2.769 um (the private protocol's figure), PID 956 um. CSP (607Ah = the position
  # of the next SYNC, the CTC torque as 60B2h, the drives' 8 kHz position/velocity loops):
  # 24.3 um. CSV: 309 um — the drives' velocity loop lets joint 3 drift (an open point of the
  # precision work, docs/plant.md); the bound guards the path, not a goal.
  set(bus_file ${PROJECT_SOURCE_DIR}/models/irb140-bus.yaml)
  add_test(NAME rt_canopen_thesis_ctc_lockstep
    COMMAND ${sys} 47460,47461,47462 7960 3.3 "--lockstep --bus-file ${bus_file}" -- --lockstep --bus-file ${bus_file})
  add_test(NAME rt_canopen_thesis_pid_lockstep
    COMMAND ${sys} 47463,47464,47465 7961 1000 "--lockstep --bus-file ${bus_file}" -- --lockstep --bus-file ${bus_file} --controller pid)
  add_test(NAME rt_canopen_thesis_csv_lockstep
    COMMAND ${sys} 47466,47467,47468 7962 400 "--lockstep --bus-file ${bus_file}" -- --lockstep --bus-file ${bus_file} --mode CSV)
  add_test(NAME rt_canopen_thesis_csp_lockstep
    COMMAND ${sys} 47469,47470,47471 7963 30 "--lockstep --bus-file ${bus_file}" -- --lockstep --bus-file ${bus_file} --mode CSP)
  # The plant starts away from the program's start: --start first runs the MoveJ to it, built
  # and limit-checked by the trajectory builder; the program then runs from where it begins
  # (a run from the wrong start would miss the 3.3 um by millimetres).
  add_test(NAME rt_canopen_move_to_start_lockstep
    COMMAND ${sys} 47472,47473,47474 7964 3.3 "--lockstep --bus-file ${bus_file} --q0 10,-5,8,20,-15,30" -- --lockstep --bus-file ${bus_file})
  set_tests_properties(rt_canopen_thesis_ctc_lockstep rt_canopen_thesis_pid_lockstep rt_canopen_thesis_csv_lockstep
    rt_canopen_thesis_csp_lockstep PROPERTIES
    PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:" LABELS system)
  set_tests_properties(rt_canopen_move_to_start_lockstep PROPERTIES
    PASS_REGULAR_EXPRESSION "moves to the start: 1 .*PASS: max TCP" FAIL_REGULAR_EXPRESSION "FAIL:" LABELS system)
  add_test(NAME rt_commands COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/commands.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 47404 7904)
  set_tests_properties(rt_commands PROPERTIES RUN_SERIAL TRUE)
  # The bus-load check refuses a rate the configured bus cannot carry, and says why.
  add_test(NAME rt_refuses_rate_over_busload
    COMMAND irb140-rt --private-protocol --bus udp://239.255.40.1:47480 --rate 4000 --duration 0.1 --priority 0 -q)
  set_tests_properties(rt_refuses_rate_over_busload PROPERTIES WILL_FAIL TRUE)
  add_test(NAME rt_refuses_rate_over_busload_message
    COMMAND irb140-rt --private-protocol --bus udp://239.255.40.1:47481 --rate 4000 --duration 0.1 --priority 0 -q)
  set_tests_properties(rt_refuses_rate_over_busload_message PROPERTIES
    PASS_REGULAR_EXPRESSION "error: --rate 4000 Hz does not fit CAN FD 1/5 Mbit/s.*at most 10[0-9][0-9] Hz")
  # --payload: a bad payload file (here a program) is refused before the bus opens, naming the
  # file, line, key and why
  add_test(NAME rt_payload_bad_file
    COMMAND irb140-rt --bus udp://239.255.40.1:47482 --payload ${PROJECT_SOURCE_DIR}/tests/data/payload/joint1-only.yaml
            --duration 0.1 --priority 0 -q)
  set_tests_properties(rt_payload_bad_file PROPERTIES
    PASS_REGULAR_EXPRESSION "irb140-rt: cannot add payload '.*joint1-only.yaml': .*joint1-only.yaml:4:1: name: unknown key 'name'")
  if(NOT IRB140_SANITIZE)
    # The whole thesis trajectory (commands, program, limits, telemetry) without one allocator
    # call on the loop thread after its start: alloc_run.sh exits 1 unless the program completed
    # in at least duration x rate cycles with a count of 0 (the exit status is the check).
    add_test(NAME rt_loop_allocation_free
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/alloc_run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 47406 7906)
    set_tests_properties(rt_loop_allocation_free PROPERTIES TIMEOUT 120
      FAIL_REGULAR_EXPRESSION "loop thread allocator calls after start: [1-9]")
  endif()
  # The CiA 301/402 master (--bus-file) against six python-canopen slaves on two user-space
  # buses (tests/canopen/rt_interop.py: the dictionary, PDOs, heartbeats and CiA 402 state
  # machine of the slaves are the test's own): configuration in CiA 301 order, SYNC counter,
  # every RPDO against the executive's LCM log, quick stop at the exact cycle of an EMCY and
  # of a heartbeat loss. Ports 47420-47452 (three per test: the bus file's buses), LCM 7920-7930.
  set(interop ${PROJECT_BINARY_DIR}/venv/bin/python ${PROJECT_SOURCE_DIR}/tests/canopen/rt_interop.py
      --rt $<TARGET_FILE:irb140-rt> --bus-file ${PROJECT_SOURCE_DIR}/models/irb140-bus.yaml
      --types ${PROJECT_BINARY_DIR}/lcm_types/python)
  add_test(NAME rt_interop_python_slaves_normal COMMAND ${interop} --scenario normal --ports 47420 --lcm-port 7920)
  add_test(NAME rt_interop_python_slaves_emcy COMMAND ${interop} --scenario emcy --ports 47423 --lcm-port 7921)
  add_test(NAME rt_interop_python_slaves_heartbeat COMMAND ${interop} --scenario heartbeat --ports 47426 --lcm-port 7922)
  # the position and velocity modes: 607Ah / 60FFh from the logged reference, 60B2h = tau
  add_test(NAME rt_interop_python_slaves_csp COMMAND ${interop} --scenario normal --mode CSP --ports 47429 --lcm-port 7924)
  add_test(NAME rt_interop_python_slaves_csv COMMAND ${interop} --scenario normal --mode CSV --ports 47432 --lcm-port 7925)
  add_test(NAME rt_interop_python_slaves_no_heartbeat COMMAND ${interop} --scenario no_heartbeat --ports 47435 --lcm-port 7930)
  # an error frame on bus B (error-passive, bus-off): quick stop from that cycle, the bus named
  add_test(NAME rt_interop_python_slaves_error_passive COMMAND ${interop} --scenario error_passive --ports 47438 --lcm-port 7928)
  add_test(NAME rt_interop_python_slaves_bus_off COMMAND ${interop} --scenario bus_off --ports 47441 --lcm-port 7929)
  # boot failures name node, object and what was expected: a wrong product code 1018h.2, an
  # SDO abort (6060h read-only in the slave's dictionary); no SYNC is ever sent
  add_test(NAME rt_interop_python_slaves_bad_identity COMMAND ${interop} --scenario bad_identity --ports 47444 --lcm-port 7926)
  add_test(NAME rt_interop_python_slaves_sdo_abort COMMAND ${interop} --scenario sdo_abort --ports 47447 --lcm-port 7927)
  set_tests_properties(rt_interop_python_slaves_normal rt_interop_python_slaves_emcy rt_interop_python_slaves_heartbeat
    rt_interop_python_slaves_csp rt_interop_python_slaves_csv rt_interop_python_slaves_bad_identity
    rt_interop_python_slaves_sdo_abort rt_interop_python_slaves_error_passive rt_interop_python_slaves_bus_off
    rt_interop_python_slaves_no_heartbeat PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 300 PASS_REGULAR_EXPRESSION " 0 failed" FAIL_REGULAR_EXPRESSION "FAIL" LABELS system)
  if(NOT IRB140_SANITIZE)
    # the master's cycle (SYNC, PDOs, heartbeats, EMCY and the fault it causes) allocates nothing
    add_test(NAME rt_canopen_loop_allocation_free
      COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python ${PROJECT_SOURCE_DIR}/tests/canopen/rt_interop.py
              --rt $<TARGET_FILE:irb140-rt-alloccheck> --alloc-check --bus-file ${PROJECT_SOURCE_DIR}/models/irb140-bus.yaml
              --types ${PROJECT_BINARY_DIR}/lcm_types/python --scenario emcy --ports 47450 --lcm-port 7923)
    set_tests_properties(rt_canopen_loop_allocation_free PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 300
      PASS_REGULAR_EXPRESSION " 0 failed" FAIL_REGULAR_EXPRESSION "FAIL" LABELS system)
  endif()
  # --bus-file: in real time, a rate whose worst cycle does not fit a bus is refused with the
  # numbers (the shipped network fits 1 kHz, at most about 1.1 kHz).
  add_test(NAME rt_canopen_refuses_rate_over_busload
    COMMAND irb140-rt --bus-file ${PROJECT_SOURCE_DIR}/models/irb140-bus.yaml
            --bus udp://239.255.40.1:47453,udp://239.255.40.1:47454,udp://239.255.40.1:47455 --rate 1250
            --duration 0.1 --priority 0 -q)
  set_tests_properties(rt_canopen_refuses_rate_over_busload PROPERTIES
    PASS_REGULAR_EXPRESSION "error: bus A .*worst [0-9.]+ us of the 800.0 us period .*does not fit; at most [0-9]+ Hz"
    FAIL_REGULAR_EXPRESSION "irb140-rt: boot|booted") # a rate accepted would go on to the boot
  # Root is needed for the real-time setup only: --user leaves it before the first cycle.
  add_test(NAME rt_drops_root
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/drop_root.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 47575,47576,47577 7907)
  set_tests_properties(rt_drops_root PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "PASS")
  # --cpu: the loop alone on its CPU, the other threads off it; --cpu-latency held while running.
  add_test(NAME rt_cpu_placement
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpu_placement.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 47578,47579,47580 7908)
  set_tests_properties(rt_cpu_placement PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "PASS")
  add_test(NAME rt_wake_early_bound COMMAND irb140-rt --rate 1000 --wake-early 500 --priority 0)
  set_tests_properties(rt_wake_early_bound PROPERTIES
    PASS_REGULAR_EXPRESSION "--wake-early 500 us is half the period \\(1000 us\\) or more")
  # The wake-up analysis of scripts/trace-wakeup.sh on a trace with a known answer.
  add_test(NAME rt_trace_wakeup_analysis
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/trace_wakeup_test.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(rt_trace_wakeup_analysis PROPERTIES PASS_REGULAR_EXPRESSION "PASS")
  # Bad options are refused with the option named.
  add_test(NAME rt_bad_option COMMAND irb140-rt --omega nan)
  set_tests_properties(rt_bad_option PROPERTIES PASS_REGULAR_EXPRESSION "--omega: 'nan' is not a number")
  set_tests_properties(rt_thesis_ctc_lockstep_private_protocol rt_thesis_ctc_realtime rt_commands
    PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS")
endif()

# Fault-injection runs (rt/tests/faults.cmake, when present)
include(${CMAKE_CURRENT_SOURCE_DIR}/tests/faults.cmake OPTIONAL)
