# irb140-dbc-gen: the DBC of a bus file's CANopen network (tools/dbc/dbc_gen.c), with the
# executive's PDO mapping (rt/pdo_map.c).
if(TARGET irb140_rt_core)
  add_executable(irb140-dbc-gen dbc_gen.c)
  target_link_libraries(irb140-dbc-gen PRIVATE irb140_rt_core)
  if(IRB140_BUILD_TESTS)
    # cantools loads the generated DBC and decodes frames made by the library's encoders (the
    # PDO codec irb140_co_pdo_pack, SYNC, NMT, EMCY, heartbeat, TIME) to the values encoded:
    # tests/dbc/test_dbc.py, the check of the private protocol's DBC, fails on any mismatch
    # and on any message or signal of the DBC never exercised.
    add_executable(irb140-dbc-pdo-dump ${PROJECT_SOURCE_DIR}/tests/dbc/dump_pdo_frames.c)
    target_link_libraries(irb140-dbc-pdo-dump PRIVATE irb140_rt_core)
    foreach(mode CST CSP CSV)
      # dbc_generated: the bus file's mode (CST); dbc_generated_CSP, _CSV: the others' RPDOs
      set(name dbc_generated_${mode})
      if(mode STREQUAL "CST")
        set(name dbc_generated)
      endif()
      add_test(NAME ${name}
        COMMAND sh -c "\"$0\" \"$1\" --mode $3 > \"$2\" && \"$4\" \"$5\" --dump \"$6\" --dump-arg \"$1\" --dump-arg $3 --dbc \"$2\""
                $<TARGET_FILE:irb140-dbc-gen> ${PROJECT_SOURCE_DIR}/models/irb140-bus.yaml
                ${CMAKE_CURRENT_BINARY_DIR}/irb140-bus-${mode}.dbc ${mode}
                ${PROJECT_BINARY_DIR}/venv/bin/python ${PROJECT_SOURCE_DIR}/tests/dbc/test_dbc.py
                $<TARGET_FILE:irb140-dbc-pdo-dump>)
      # the exit status is the check (test_dbc.py exits 1 on any mismatch)
      set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED python_venv TIMEOUT 120 LABELS system)
    endforeach()
  endif()
endif()
