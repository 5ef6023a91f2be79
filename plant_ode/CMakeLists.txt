if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# The ODE plant daemon irb140-plant and its tests (docs/plant.md).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_library(irb140_plant_core STATIC plant_arm.c plant_drives.c plant_sim.c plant_axis.c)
target_link_libraries(irb140_plant_core PUBLIC irb140 PkgConfig::ODE m)
target_include_directories(irb140_plant_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(irb140_plant_core PUBLIC _POSIX_C_SOURCE=200809L)

# The daemon by role (docs/plant.md, "Inside"): options, the drives' protocol, the clock,
# truth on LCM, the loop, the bench, and a thin main.
add_executable(irb140-plant plant_main.c plant_options.c drive_node.c sync_clock.c truth_lcm.c
               plant_loop.c plant_bench.c drive_node402.c plant_loop402.c)
target_link_libraries(irb140-plant PRIVATE irb140_plant_core irb140_lcm irb140::cli)
target_compile_definitions(irb140-plant PRIVATE
  PLANT_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/irb140.yaml"
  PLANT_DEFAULT_DRIVES="${PROJECT_SOURCE_DIR}/models/irb140-drives.yaml")

if(IRB140_BUILD_TESTS)
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
  # The tests and their helpers live in tests/; the executables stay in this build directory
  # (scripts and tests run them from there).
  # In-process cross-checks of the ODE plant against the library's dynamics.
  add_executable(test_plant_dynamics tests/test_plant_dynamics.c)
  target_link_libraries(test_plant_dynamics PRIVATE irb140_plant_core PkgConfig::CMOCKA)
  target_compile_definitions(test_plant_dynamics PRIVATE
    IRB140_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  add_test(NAME test_plant_dynamics COMMAND test_plant_dynamics)
  set_tests_properties(test_plant_dynamics PROPERTIES TIMEOUT 600)
  # The CiA 402 drives (plant_axis.c) on the ODE arm in virtual time.
  add_executable(test_plant_axis tests/test_plant_axis.c)
  target_link_libraries(test_plant_axis PRIVATE irb140_plant_core PkgConfig::CMOCKA)
  target_compile_definitions(test_plant_axis PRIVATE IRB140_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  add_test(NAME test_plant_axis COMMAND test_plant_axis)
  set_tests_properties(test_plant_axis PROPERTIES TIMEOUT 300)
  # --heartbeat-floor (the lockstep drives' least wall-clock master-heartbeat time) is refused
  # outside 1016h's 16 bits, with the value named
  add_test(NAME plant_bad_heartbeat_floor COMMAND irb140-plant --heartbeat-floor 70000)
  set_tests_properties(plant_bad_heartbeat_floor PROPERTIES
    PASS_REGULAR_EXPRESSION "--heartbeat-floor: '70000' is not 1..65535 ms")

  # A scripted fake controller drives the plant over the user-space bus; one port per test.
  add_executable(irb140-fake-controller tests/fake_controller.c)
  target_link_libraries(irb140-fake-controller PRIVATE irb140 irb140::cli m)
  set(models ${PROJECT_SOURCE_DIR}/models)
  foreach(scenario lockstep realtime)
    if(scenario STREQUAL "lockstep")
      set(port 47301)
    else()
      set(port 47302)
    endif()
    add_test(NAME plant_${scenario}
      COMMAND irb140-fake-controller --scenario ${scenario} --plant $<TARGET_FILE:irb140-plant>
              --bus udp://239.255.40.1:${port} --model ${models}/irb140.yaml
              --drives ${models}/irb140-drives.yaml --truth plant_${scenario}_truth.txt)
    set_tests_properties(plant_${scenario} PROPERTIES TIMEOUT 120
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endforeach()

  # Ground truth on LCM: the listener subscribes, runs the lockstep scenario with the plant
  # publishing every 5th period (--lcm, own multicast port, ttl=0), and compares each message
  # with the plant's truth file.
  add_executable(irb140-truth-listener tests/truth_listener.c)
  target_link_libraries(irb140-truth-listener PRIVATE irb140_lcm irb140::cli m)
  set(truth_url "udpm://239.255.76.67:7741?ttl=0")
  add_test(NAME plant_truth_lcm
    COMMAND irb140-truth-listener --url ${truth_url} --every 5 --period 1e-3 --min 50
            --truth plant_truth_lcm_truth.txt --
            $<TARGET_FILE:irb140-fake-controller> --scenario lockstep --plant $<TARGET_FILE:irb140-plant>
            --bus udp://239.255.40.1:47303 --model ${models}/irb140.yaml
            --drives ${models}/irb140-drives.yaml --truth plant_truth_lcm_truth.txt
            --plant-arg --lcm --plant-arg ${truth_url} --plant-arg --truth-every --plant-arg 5)
  set_tests_properties(plant_truth_lcm PROPERTIES TIMEOUT 120
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

if(IRB140_BUILD_TESTS)
  # DBC check: frames from the library's encoders decoded by cantools (PyPI) in a venv.
  add_executable(irb140-dbc-dump ${PROJECT_SOURCE_DIR}/tests/dbc/dump_frames.c)
  target_link_libraries(irb140-dbc-dump PRIVATE irb140)
  set(IRB140_VENV ${PROJECT_BINARY_DIR}/venv)
  add_test(NAME setup_venv COMMAND ${PROJECT_SOURCE_DIR}/scripts/setup-venv.sh ${IRB140_VENV})
  set_tests_properties(setup_venv PROPERTIES FIXTURES_SETUP python_venv TIMEOUT 600)
  add_test(NAME dbc_cantools
    COMMAND ${IRB140_VENV}/bin/python ${PROJECT_SOURCE_DIR}/tests/dbc/test_dbc.py
            --dump $<TARGET_FILE:irb140-dbc-dump> --dbc ${PROJECT_SOURCE_DIR}/tools/dbc/irb140.dbc)
  set_tests_properties(dbc_cantools PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 120)

  # The CiA 402 drive's EDS: the committed models/irb140-drive.eds equals a fresh
  # irb140-plant --export-eds, and python-canopen's import_od reads the expected objects.
  add_test(NAME plant_eds
    COMMAND ${IRB140_VENV}/bin/python ${PROJECT_SOURCE_DIR}/tests/canopen/plant_eds.py
            --plant $<TARGET_FILE:irb140-plant> --eds ${models}/irb140-drive.eds
            --bus-file ${models}/irb140-bus.yaml)
  set_tests_properties(plant_eds PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 120)

  # python-canopen (RemoteNode / BaseNode402 with the EDS) as the CiA 301/402 master of the
  # plant's drives on the bus file's user-space buses (ports 47310-47312), lockstep.
  add_test(NAME plant_canopen_interop
    COMMAND ${IRB140_VENV}/bin/python ${PROJECT_SOURCE_DIR}/tests/canopen/plant_canopen_interop.py
            --plant $<TARGET_FILE:irb140-plant> --eds ${models}/irb140-drive.eds
            --bus-file ${models}/irb140-bus.yaml --model ${models}/irb140.yaml
            --drives ${models}/irb140-drives.yaml --port 47310)
  set_tests_properties(plant_canopen_interop PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 180
    LABELS system)
endif()
