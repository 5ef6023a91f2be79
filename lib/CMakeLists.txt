if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# The core library: one folder per layer under src/ (docs/architecture.md gives their order),
# one algorithm per file, public C99 headers under include/irb140/<layer>/.
# lib/layers.txt: the layers, lowest first, and which each may use (checked by lib_layers)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt layer_lines REGEX "^[a-z_]+:")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt)
set(IRB140_LAYERS)
foreach(line ${layer_lines})
  string(REGEX MATCH "^[a-z_]+" layer "${line}")
  list(APPEND IRB140_LAYERS ${layer})
endforeach()
set(IRB140_LIB_SOURCES)
foreach(layer ${IRB140_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.c
                                            ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.cpp)
  list(APPEND IRB140_LIB_SOURCES ${layer_sources})
endforeach()
# Link order is code layout: with quaternion.c's object elsewhere in the layer,
# irb140_fk_pose (the same machine code) ran 5-8 % slower on the Intel machine of
# docs/performance.md; relinking the same objects in other orders moved it between 131 and
# 149 ns. quaternion.c sits right before fk.c, its caller, as in the flat tree before.
set(first ${CMAKE_CURRENT_SOURCE_DIR}/src/kinematics/quaternion.c)
list(REMOVE_ITEM IRB140_LIB_SOURCES ${first})
list(FIND IRB140_LIB_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/kinematics/fk.c at)
list(INSERT IRB140_LIB_SOURCES ${at} ${first})
# The arm's network, models/irb140-bus.yaml, built in (irb140_bus_config_builtin): the programs'
# default without a file of their own, from the one copy of the file.
set(bus_yaml ${CMAKE_CURRENT_SOURCE_DIR}/../models/irb140-bus.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${bus_yaml})
file(READ ${bus_yaml} bus_yaml_hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bus_yaml_bytes "${bus_yaml_hex}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/irb140_bus_builtin.inc
     CONTENT "${bus_yaml_bytes}\n" @ONLY)
add_library(irb140 ${IRB140_LIB_SOURCES})
add_library(irb140::irb140 ALIAS irb140)
target_include_directories(irb140 PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(irb140 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(irb140 PRIVATE Eigen3::Eigen PkgConfig::YAML PkgConfig::MSGPACK m)
target_compile_definitions(irb140 PRIVATE _POSIX_C_SOURCE=200809L)
# The algorithms are small fixed-size loops: let the compiler unroll them.
target_compile_options(irb140 PRIVATE -O3 -fno-math-errno)
# The batched forms pass 4-double vectors between always-inline helpers
# (core/lanes_internal.h), never across a call: GCC's note on that ABI is noise there.
file(GLOB batch_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*_batch.c
     ${CMAKE_CURRENT_SOURCE_DIR}/src/model/batch.c ${CMAKE_CURRENT_SOURCE_DIR}/src/core/cpu.c)
set_source_files_properties(${batch_sources} PROPERTIES COMPILE_OPTIONS -Wno-psabi)

if(IRB140_BUILD_TESTS)
  # Library code never prints: no object of the archive may reference stdout/stderr, the
  # printf/puts/perror family or their fortified __*_chk forms (scripts/check-lib-never-prints.sh
  # lists the rule); the exit status is the check.
  add_test(NAME lib_never_prints
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-lib-never-prints.sh $<TARGET_FILE:irb140>)
  # Layering: no object or #include of a layer reaches a layer lib/layers.txt does not allow
  # it; lib_layers_selftest plants a core -> dynamics call and must see it.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_library(irb140_layer_violation OBJECT EXCLUDE_FROM_ALL
    ${PROJECT_SOURCE_DIR}/tests/layers/core_calls_dynamics.c)
  target_include_directories(irb140_layer_violation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  add_custom_target(irb140_layer_violation_objects ALL DEPENDS irb140_layer_violation)
  set(layer_check ${PROJECT_SOURCE_DIR}/scripts/check-lib-layers.py
      ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt ${CMAKE_CURRENT_SOURCE_DIR}/src)
  add_test(NAME lib_layers COMMAND Python3::Interpreter ${layer_check} $<TARGET_OBJECTS:irb140>)
  add_test(NAME lib_layers_selftest COMMAND Python3::Interpreter
    ${PROJECT_SOURCE_DIR}/scripts/check-lib-layers.py --expect core:dynamics
    --as core:$<TARGET_OBJECTS:irb140_layer_violation>
    ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt ${CMAKE_CURRENT_SOURCE_DIR}/src $<TARGET_OBJECTS:irb140>)
  set_tests_properties(lib_layers lib_layers_selftest PROPERTIES LABELS unit)
endif()
