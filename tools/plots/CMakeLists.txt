if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# irb140-plots: the thesis' figures and CSV export from LCM logs (docs/monitoring.md).
# Python (matplotlib, lcm) in the build's venv, created on first use by tools/plots/setup-venv.sh.
if(NOT TARGET irb140_lcm)
  return()
endif()
set(IRB140_VENV_DIR ${PROJECT_BINARY_DIR}/venv)
set(IRB140_PLOTS_SETUP ${CMAKE_CURRENT_SOURCE_DIR}/setup-venv.sh)
set(IRB140_PLOTS_REQUIREMENTS ${CMAKE_CURRENT_SOURCE_DIR}/requirements.txt)
set(IRB140_PLOTS_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/irb140_plots.py)
configure_file(irb140-plots.in ${PROJECT_BINARY_DIR}/tools/irb140-plots @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
# `cmake --build build --target plots-venv`: create the venv now.
add_custom_target(plots-venv COMMAND ${IRB140_PLOTS_SETUP} ${IRB140_VENV_DIR} ${IRB140_PLOTS_REQUIREMENTS} VERBATIM)

if(IRB140_BUILD_TESTS AND TARGET irb140-plant AND TARGET irb140-rt)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/test)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME setup_venv_plots COMMAND ${IRB140_PLOTS_SETUP} ${IRB140_VENV_DIR} ${IRB140_PLOTS_REQUIREMENTS})
  set_tests_properties(setup_venv_plots PROPERTIES FIXTURES_SETUP venv_plots TIMEOUT 900)
  # Two short runs (CTC and PID) that leave LCM logs for the figures and the comparison.
  set(short_run ${PROJECT_SOURCE_DIR}/tools/top/short-run.sh)
  add_test(NAME plots_run_ctc COMMAND ${short_run} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/models 47131 7731 ${work}/ctc.lcm)
  add_test(NAME plots_run_pid COMMAND ${short_run} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/models 47132 7732 ${work}/pid.lcm
           -- --controller pid)
  set_tests_properties(plots_run_ctc plots_run_pid PROPERTIES FIXTURES_SETUP plots_logs TIMEOUT 120)
  add_test(NAME plots_figures_csv
    COMMAND ${IRB140_VENV_DIR}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.py ${PROJECT_BINARY_DIR}/tools/irb140-plots
            ${IRB140_LCM_PYTHON_DIR} ${work} ${PROJECT_SOURCE_DIR}/models/irb140.yaml)
  set_tests_properties(plots_figures_csv PROPERTIES FIXTURES_REQUIRED "venv_plots;plots_logs" TIMEOUT 300)
endif()
