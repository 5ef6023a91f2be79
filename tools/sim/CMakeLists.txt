if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# irb140-sim: offline closed-loop simulator (trajectory program + controller + plant).
add_executable(irb140-sim main.c sim_run.c gain_search.c)
target_link_libraries(irb140-sim PRIVATE irb140 irb140::cli m)
target_compile_definitions(irb140-sim PRIVATE _POSIX_C_SOURCE=200809L)
# --search runs irb140-sweep (the Python package's sweep engine on Dask): the build tree's
# wrapper when there is one (python/CMakeLists.txt), else $IRB140_SWEEP or the PATH's.
if(IRB140_BUILD_PYTHON)
  target_compile_definitions(irb140-sim PRIVATE IRB140_SWEEP_BUILD="${PROJECT_BINARY_DIR}/tools/irb140-sweep")
endif()
set_target_properties(irb140-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
install(TARGETS irb140-sim RUNTIME DESTINATION bin)

if(IRB140_BUILD_TESTS)
  set(_traj ${PROJECT_SOURCE_DIR}/trajectories)
  add_test(NAME irb140-sim.help COMMAND irb140-sim --help)
  add_test(NAME irb140-sim.ctc100 COMMAND irb140-sim --program ${_traj}/thesis.yaml --controller ctc --omega 100
           --max-error-um 3.5)
  add_test(NAME irb140-sim.pid COMMAND irb140-sim --program ${_traj}/thesis.yaml --controller pid --max-error-um 1200)
  add_test(NAME irb140-sim.rapid-demo COMMAND irb140-sim --program ${_traj}/rapid_demo.yaml --quiet --csv rapid_demo.csv)
  if(IRB140_BUILD_PYTHON)
    # the search is a front end of irb140-sweep: 4 runs on a Dask LocalCluster of 2 processes
    add_test(NAME irb140-sim.search COMMAND irb140-sim --search omega --grid 50:200:4 --jobs 2 --no-waits)
    add_test(NAME irb140-sim.search-pid COMMAND irb140-sim --search pid --grid 0.5:2:3 --jobs 1 --no-waits)
    set_tests_properties(irb140-sim.search irb140-sim.search-pid PROPERTIES LABELS "python" TIMEOUT 300)
  endif()
  # `speed: max` programs (timing.h): timed and run; refused before the run, naming the joint
  # and the limit, when joint 2's torque limit (40 N·m) is below gravity's on the path
  add_test(NAME irb140-sim.speed-max COMMAND irb140-sim --program ${_traj}/rapid_max.yaml --quiet)
  add_test(NAME irb140-sim.speed-max-refused COMMAND sh -c
           "perl -pe 's/tau_max: 150/++$n == 2 ? \"tau_max: 40\" : $&/e' ${PROJECT_SOURCE_DIR}/models/irb140.yaml > weak-joint2.yaml && \
            { $<TARGET_FILE:irb140-sim> --program ${_traj}/thesis_max.yaml --model weak-joint2.yaml --quiet 2> refused.txt; \
              test $? -eq 1; } && cat refused.txt && grep -q 'time-optimal move refused: .*joint 2: .*tau_max' refused.txt")
  add_test(NAME irb140-sim.bad-option COMMAND irb140-sim --frobnicate)
  add_test(NAME irb140-sim.missing-program COMMAND irb140-sim --program no/such/file.yaml)
  add_test(NAME irb140-sim.bad-omega COMMAND irb140-sim --omega -3)
  set_tests_properties(irb140-sim.bad-option irb140-sim.missing-program irb140-sim.bad-omega
                       PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(irb140-sim.help PROPERTIES PASS_REGULAR_EXPRESSION "Examples:")
  # --profile names a profile of --drives; a bad payload file is refused with file, line, key, why
  add_test(NAME irb140-sim.profile-without-drives COMMAND irb140-sim --profile realistic)
  set_tests_properties(irb140-sim.profile-without-drives PROPERTIES
    PASS_REGULAR_EXPRESSION "--profile needs --drives FILE")
  add_test(NAME irb140-sim.bad-payload
    COMMAND irb140-sim --payload ${PROJECT_SOURCE_DIR}/tests/data/payload/joint1-only.yaml)
  set_tests_properties(irb140-sim.bad-payload PROPERTIES
    PASS_REGULAR_EXPRESSION "cannot add payload '.*joint1-only.yaml': .*joint1-only.yaml:4:1: name: unknown key 'name'")
  if(IRB140_BUILD_PYTHON)
    set_tests_properties(irb140-sim.search PROPERTIES PASS_REGULAR_EXPRESSION "best 1: ")
  endif()
endif()
