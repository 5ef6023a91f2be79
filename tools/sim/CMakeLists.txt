# irb140-sim: offline closed-loop simulator (trajectory program + controller + plant).
add_executable(irb140-sim main.c sim_run.c gain_search.c)
target_link_libraries(irb140-sim PRIVATE irb140 m)
target_compile_definitions(irb140-sim PRIVATE _POSIX_C_SOURCE=200809L)
set_target_properties(irb140-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
install(TARGETS irb140-sim RUNTIME DESTINATION bin)

if(IRB140_BUILD_TESTS)
  set(_traj ${PROJECT_SOURCE_DIR}/trajectories)
  add_test(NAME irb140-sim.help COMMAND irb140-sim --help)
  add_test(NAME irb140-sim.ctc100 COMMAND irb140-sim --program ${_traj}/thesis.yaml --controller ctc --omega 100
           --max-error-um 3.5)
  add_test(NAME irb140-sim.pid COMMAND irb140-sim --program ${_traj}/thesis.yaml --controller pid --max-error-um 1200)
  add_test(NAME irb140-sim.rapid-demo COMMAND irb140-sim --program ${_traj}/rapid_demo.yaml --quiet --csv rapid_demo.csv)
  add_test(NAME irb140-sim.search COMMAND irb140-sim --search omega --grid 50:200:4 --jobs 2 --no-waits)
  add_test(NAME irb140-sim.bad-option COMMAND irb140-sim --frobnicate)
  add_test(NAME irb140-sim.missing-program COMMAND irb140-sim --program no/such/file.yaml)
  add_test(NAME irb140-sim.bad-omega COMMAND irb140-sim --omega -3)
  set_tests_properties(irb140-sim.bad-option irb140-sim.missing-program irb140-sim.bad-omega
                       PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(irb140-sim.help PROPERTIES PASS_REGULAR_EXPRESSION "Examples:")
  set_tests_properties(irb140-sim.search PROPERTIES PASS_REGULAR_EXPRESSION "best 1: ")
endif()
