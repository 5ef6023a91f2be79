# Fault-injection runs (docs/reliability.md): the plant and the executive as separate
# processes on the CiA 301/402 network of models/irb140-bus.yaml (--bus-file, whatever
# irb140-rt's default protocol), faults injected into the processes, the buses and the command
# channel, each run asserting from the executive's exit status, output and LCM log (check_log).
# Ports: three user-space buses per test (A, B, C of the bus file) in 47500-47599 (47550-47559:
# test_hostile_udpbus; 47575-47580: rt_drops_root, rt_cpu_placement), LCM 8000-8099
# (tests/CMakeLists.txt lists the others).
if(NOT IRB140_BUILD_TESTS)
  return()
endif()

set(_faults ${CMAKE_CURRENT_SOURCE_DIR}/tests)

add_executable(check_log ${_faults}/check_log.c)
target_link_libraries(check_log PRIVATE irb140_lcm m)
add_executable(fault_inject ${_faults}/fault_inject.c)
target_link_libraries(fault_inject PRIVATE irb140)
add_executable(fault_lcm ${_faults}/fault_lcm.c)
target_link_libraries(fault_lcm PRIVATE irb140_lcm m)
set_target_properties(check_log fault_inject fault_lcm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/rt/tests)

set(_args ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# Lockstep: deterministic (the same counts and errors on any machine), may run in parallel.
set(_lockstep_tests fault_plant_kill fault_signals_lockstep fault_exec_kill_lockstep fault_lcm_commands_lockstep)
# fault_ports(VAR FIRST): "FIRST,FIRST+1,FIRST+2", the buses A, B, C of one test
function(fault_ports var first)
  math(EXPR b "${first}+1")
  math(EXPR c "${first}+2")
  set(${var} "${first},${b},${c}" PARENT_SCOPE)
endfunction()
fault_ports(_p 47500)
add_test(NAME fault_plant_kill COMMAND ${_faults}/fault_plant_kill.sh ${_args} ${_p} 8001)
fault_ports(_p 47503)
add_test(NAME fault_signals_lockstep COMMAND ${_faults}/fault_signals.sh ${_args} ${_p} 8002 lockstep)
fault_ports(_p 47506)
add_test(NAME fault_exec_kill_lockstep COMMAND ${_faults}/fault_exec_kill.sh ${_args} ${_p} 8003 lockstep)
fault_ports(_p 47509)
add_test(NAME fault_lcm_commands_lockstep COMMAND ${_faults}/fault_lcm_commands.sh ${_args} ${_p} 8004 lockstep)
# bus faults: TPDOs lost, delayed, duplicated (udp://G:P?... on the master's receive side of
# every bus), the same seed twice, hostile frames on the buses, error frames, bus-off, an EMCY
set(_port 47512)
set(_lcm 8020)
foreach(scenario loss1 loss10 loss10_tolerant delay dup same_seed unknown baddlc badvalue errpassive busoff emcy)
  fault_ports(_p ${_port})
  add_test(NAME fault_bus_${scenario} COMMAND ${_faults}/fault_bus.sh ${_args} ${_p} ${_lcm} ${scenario})
  list(APPEND _lockstep_tests fault_bus_${scenario})
  math(EXPR _port "${_port}+3")
  math(EXPR _lcm "${_lcm}+1")
endforeach()
set_tests_properties(${_lockstep_tests} PROPERTIES TIMEOUT 240 PASS_REGULAR_EXPRESSION "PASS"
  FAIL_REGULAR_EXPRESSION "FAIL:" SKIP_RETURN_CODE 77 LABELS "system;fault")

# Real time (wall clock, SCHED_FIFO): what only real time shows, the drives' SYNC watchdog and
# the loop under signals, CPU load and hostile commands. Run alone, the plant at SCHED_FIFO 70
# and the loop at 80; a machine stall makes a run inconclusive (stall.sh).
set(_rt_tests "")
macro(fault_rt name)
  add_test(NAME ${name} COMMAND ${ARGN})
  list(APPEND _rt_tests ${name})
endmacro()
fault_ports(_p 47560)
fault_rt(fault_exec_kill ${_faults}/fault_exec_kill.sh ${_args} ${_p} 8010 realtime)
fault_ports(_p 47563)
fault_rt(fault_signals ${_faults}/fault_signals.sh ${_args} ${_p} 8011 realtime)
fault_ports(_p 47566)
fault_rt(fault_cpu_stress ${_faults}/fault_stress.sh ${_args} ${_p} 8040)
fault_ports(_p 47569)
fault_rt(fault_lcm_commands ${_faults}/fault_lcm_commands.sh ${_args} ${_p} 8041 realtime)
fault_ports(_p 47572)
fault_rt(fault_loop_stall ${_faults}/fault_stall.sh ${_args} ${_p} 8042)
fault_ports(_p 47581)
fault_rt(fault_heartbeat_loss ${_faults}/fault_heartbeat_loss.sh ${_args} ${_p} 8043)
set_tests_properties(${_rt_tests} PROPERTIES RUN_SERIAL TRUE TIMEOUT 240 PASS_REGULAR_EXPRESSION "PASS"
  FAIL_REGULAR_EXPRESSION "FAIL:" SKIP_RETURN_CODE 77 LABELS "realtime;fault")
include(${PROJECT_SOURCE_DIR}/tests/vm/vm.cmake)
