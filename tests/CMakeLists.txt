if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# Every tests/test_*.c is one CMocka program and one ctest test of the same name.
#
# Tests that use the network get their own ports so that ctest -j never mixes them
# (user-space bus on 239.255.40.1, LCM on 239.255.76.67, all ttl 0):
#   bus  47100-47199 tools/, 47200-47299 test_can_udpbus, 47300-47399 plant_ode/, 47400-47499 rt/,
#        47500-47599 rt/tests/faults.cmake (three buses per test; 47550-47559 test_hostile_udpbus,
#        47575-47580 rt_drops_root and rt_cpu_placement), 47600-47699 tools/ident/, 47770-47779 python_can/,
#        47780-47789 test_canopen_sdo; rt/: 47420-47443 the CANopen master (rt_interop_*)
#   LCM   7700-7899 tools/ and plant_ode/, 7900-7999 rt/, 8000-8099 faults, 8100-8199 tools/ident/
file(GLOB IRB140_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
add_library(irb140_testutil STATIC testutil.c)
target_link_libraries(irb140_testutil PUBLIC irb140 PkgConfig::CMOCKA m)
target_include_directories(irb140_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(irb140_testutil PUBLIC
  _POSIX_C_SOURCE=200809L
  IRB140_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  IRB140_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
foreach(src ${IRB140_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE irb140_testutil)
  # tests of a program's internals link that program's core library
  if(name MATCHES "^test_internal_")
    # white-box tests of the library's internal helpers
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TIMEOUT 300)
endforeach()
# The CANopen EDS test reads and writes the test dictionary of tests/canopen/ (which the
# python-canopen checks below share).
target_sources(test_canopen_eds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/canopen/eds_test_od.c)
# Command-line tests of the tools are registered next to the tools (tools/CMakeLists.txt), and
# the executive's and the plant's unit tests beside them (rt/tests/, plant_ode/tests/).

# test_can_socketcan needs a vcan0 interface: without one it exits 77 and ctest reports it as
# Skipped, not Passed. The error path without an interface (test_can_socketcan_missing) runs
# everywhere; tests/vm/ runs test_can_socketcan with a vcan0.
set_tests_properties(test_can_socketcan PROPERTIES SKIP_RETURN_CODE 77)

# python-can's udp_multicast interface against the user-space bus, both ways, and can.logger
# recording it (python-can and msgpack in the build's venv: scripts/requirements.txt).
add_executable(udpbus_peer python_can/udpbus_peer.c)
target_link_libraries(udpbus_peer PRIVATE irb140)
add_test(NAME can_udpbus_python_can
  COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/python_can/test_python_can.py
          --peer $<TARGET_FILE:udpbus_peer> --port 47770)
set_tests_properties(can_udpbus_python_can PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 120
  LABELS system)

# python-canopen (PyPI, in the build's venv: scripts/requirements.txt) as the independent peer
# of the CANopen layer: its SdoClient and SdoServer against the library's server and client
# through frames on a program's stdin/stdout (sdo_peer), its EDS reader and writer against
# the library's export and import (eds_tool). The venv comes from the python_venv fixture.
add_executable(irb140-sdo-peer canopen/sdo_peer.c canopen/eds_test_od.c)
add_executable(irb140-eds-tool canopen/eds_tool.c canopen/eds_test_od.c)
foreach(tool irb140-sdo-peer irb140-eds-tool)
  target_link_libraries(${tool} PRIVATE irb140)
  target_compile_definitions(${tool} PRIVATE _POSIX_C_SOURCE=200809L)
endforeach()
add_test(NAME sdo_python_canopen COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python
         ${CMAKE_CURRENT_SOURCE_DIR}/canopen/sdo_python_canopen.py --peer $<TARGET_FILE:irb140-sdo-peer>)
add_test(NAME eds_python_canopen COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python
         ${CMAKE_CURRENT_SOURCE_DIR}/canopen/eds_python_canopen.py --tool $<TARGET_FILE:irb140-eds-tool>
         --workdir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(sdo_python_canopen eds_python_canopen PROPERTIES FIXTURES_REQUIRED python_venv
                     LABELS system TIMEOUT 120)

# The canopen layer against python-canopen (PyPI, pinned in scripts/requirements.txt): frames
# from the library's encoders (tests/canopen/dump_canopen.c) compared with python-canopen's
# encoders and decoders over python-can's in-process virtual bus, and python's frames through
# the library's decoders. Needs the venv of setup_venv (plant_ode/CMakeLists.txt).
add_executable(irb140-canopen-dump ${CMAKE_CURRENT_SOURCE_DIR}/canopen/dump_canopen.c)
target_link_libraries(irb140-canopen-dump PRIVATE irb140)
add_test(NAME canopen_python
  COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/canopen/test_python_canopen.py
          --dump $<TARGET_FILE:irb140-canopen-dump>)
set_tests_properties(canopen_python PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 120 LABELS system)

# The online jerk-limited moves (lib/src/trajectory/online_move.c) against ruckig (PyPI, pinned
# in scripts/requirements.txt): durations within 1 % on random start/target states (moving
# starts included), every sample within the limits by finite differences, the target reached.
add_executable(irb140-online-dump ${CMAKE_CURRENT_SOURCE_DIR}/online/online_move_dump.c)
target_link_libraries(irb140-online-dump PRIVATE irb140 m)
add_test(NAME online_move_ruckig
  COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/online/test_online_ruckig.py
          --dump $<TARGET_FILE:irb140-online-dump> --workdir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(online_move_ruckig PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 300
                     LABELS "unit;python")
# The timing layer against toppra (PyPI, in the build's venv: scripts/requirements.txt):
# irb140-topp-export writes each time-optimal move's sampled joint path, limits and profile,
# toppra parameterises the same path on the same grid under the same limits (torques from
# Pinocchio), and the durations must agree within 1 % (tests/timing/test_toppra.py).
add_executable(irb140-topp-export timing/topp_export.c)
target_link_libraries(irb140-topp-export PRIVATE irb140 m)
target_compile_definitions(irb140-topp-export PRIVATE _POSIX_C_SOURCE=200809L)
# (it imports the package: not under the sanitizers, which build none)
if(IRB140_BUILD_PYTHON)
  add_test(NAME timing_toppra
    COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/timing/test_toppra.py
            --export $<TARGET_FILE:irb140-topp-export>
            ${PROJECT_SOURCE_DIR}/trajectories/thesis_max.yaml ${PROJECT_SOURCE_DIR}/trajectories/rapid_max.yaml)
  set_tests_properties(timing_toppra PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 600
    LABELS "python"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;IRB140_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
