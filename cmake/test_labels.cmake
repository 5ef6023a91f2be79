# ctest labels (README, "Tests"): every test has one of
#   unit      library, CLI and file tests: seconds, no other process needed
#   system    the plant and the executive (and other daemons) as processes, lockstep or short:
#             deterministic
#   realtime  wall-clock runs at SCHED_FIFO, run alone; a machine stall makes one inconclusive
#   vm        SocketCAN in a qemu guest with kernel vcan
# and may add: fault (fault injection), ident (identification), browser (headless Chromium on
# irb140-view's page, set where the test is added), python (the Python package's tests and
# irb140-sim's search, its front end: they need the build's venv). A test that names none of
# the first four by the end of configuration is `unit`; slow or multi-process ones say so where
# they are added, or in the list below.
set(IRB140_SYSTEM_TESTS
  package_downstream plant_lockstep plant_truth_lcm setup_venv setup_venv_pinocchio setup_venv_plots dbc_cantools
  plots_figures_csv plots_run_ctc plots_run_pid spy_xvfb top_live_json
  setup_venv_view setup_web_view view_run_log view_browser_replay view_browser_live
  rt_commands rt_loop_allocation_free ident.e2e-daemons ident.excite ident.prior-realistic
  ident.synth-realistic ident.synth-realistic-val ident.identify-realistic ident.noise-floor-realistic
  ident.payload-3kg-identified-arm
  python_pip_install irb140-sim.search irb140-sim.search-pid python_sweep)
set(IRB140_REALTIME_TESTS plant_realtime rt_drops_root rt_cpu_placement)
# The tests that install into the build's one venv (pip, each its requirement files): each is a
# setup of every venv fixture, so that no test using the venv runs while pip may rewrite it.
set(IRB140_VENV_SETUP_TESTS setup_venv setup_venv_pinocchio setup_venv_plots setup_venv_view)
set(IRB140_VENV_FIXTURES python_venv venv_pinocchio venv_plots venv_view)

# Labels the tests of the directory it is called in (CMake 3.25 sets test properties only there):
# each CMakeLists.txt that adds tests defers a call to its end.
function(irb140_label_tests)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t ${tests})
    get_test_property(${t} LABELS labels)
    if(NOT labels)
      set(labels "")
    endif()
    if(t IN_LIST IRB140_SYSTEM_TESTS)
      list(APPEND labels system)
    elseif(t IN_LIST IRB140_REALTIME_TESTS)
      list(APPEND labels realtime)
      set_tests_properties(${t} PROPERTIES RUN_SERIAL TRUE)
    elseif(NOT labels MATCHES "(^|;)(unit|system|realtime|vm)(;|$)")
      list(APPEND labels unit)
    endif()
    if(t IN_LIST IRB140_VENV_SETUP_TESTS)
      set_tests_properties(${t} PROPERTIES FIXTURES_SETUP "${IRB140_VENV_FIXTURES}")
    endif()
    if(t MATCHES "^ident\\.")
      list(APPEND labels ident)
    endif()
    list(REMOVE_DUPLICATES labels)
    set_tests_properties(${t} PROPERTIES LABELS "${labels}")
  endforeach()
endfunction()
