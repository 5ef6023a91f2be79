if(COMMAND irb140_label_tests)
  cmake_language(DEFER CALL irb140_label_tests) # ctest labels (cmake/test_labels.cmake)
endif()
# lcm-spy with the project's types (docs/monitoring.md): lcm-gen --java of every LCM type,
# compiled against Debian's lcm.jar (liblcm-java) into irb140_lcmtypes.jar; irb140-spy-gui
# starts lcm-spy with it. Skipped (with a note) when Java or lcm.jar is missing.
find_package(Java 11 COMPONENTS Development)
find_file(IRB140_LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
find_program(LCM_GEN lcm-gen)
if(NOT Java_JAVAC_EXECUTABLE OR NOT Java_JAR_EXECUTABLE OR NOT IRB140_LCM_JAR OR NOT LCM_GEN)
  message(STATUS "lcm-spy types: skipped (needs javac, jar, lcm-gen and /usr/share/java/lcm.jar: scripts/deps/monitor.txt)")
  return()
endif()
file(GLOB lcm_types CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcm_types/*.lcm)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/java)
set(classes ${CMAKE_CURRENT_BINARY_DIR}/classes)
set(jar ${CMAKE_CURRENT_BINARY_DIR}/irb140_lcmtypes.jar)
set(java_sources "")
foreach(t ${lcm_types})
  get_filename_component(name ${t} NAME_WE)
  list(APPEND java_sources ${gen}/irb140_msg/${name}.java)
endforeach()
add_custom_command(
  OUTPUT ${jar}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${gen} ${classes}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen} ${classes}
  COMMAND ${LCM_GEN} --java --jpath ${gen} ${lcm_types}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${IRB140_LCM_JAR} -d ${classes} ${java_sources}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${classes} .
  DEPENDS ${lcm_types}
  COMMENT "lcm-gen --java + javac: irb140_lcmtypes.jar for lcm-spy"
  VERBATIM)
add_custom_target(irb140_lcmtypes_jar ALL DEPENDS ${jar})
set(IRB140_SPY_JAR ${jar} CACHE INTERNAL "the LCM types' jar for lcm-spy")
# `cmake --build build --target spy`: lcm-spy on the default LCM URL (LCM_DEFAULT_URL=... to change).
add_custom_target(spy COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/irb140-spy-gui --jar ${jar} DEPENDS ${jar} USES_TERMINAL)

find_program(XVFB Xvfb)
find_program(IMPORT import)
if(IRB140_BUILD_TESTS AND XVFB AND TARGET irb140-plant AND TARGET irb140-rt)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  list(LENGTH lcm_types n_types)
  add_test(NAME spy_xvfb
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_spy_xvfb.py ${CMAKE_CURRENT_SOURCE_DIR}/irb140-spy-gui ${jar}
            ${PROJECT_SOURCE_DIR}/tools/top/short-run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/models 47141 7741 ${n_types}
            ${CMAKE_CURRENT_BINARY_DIR}/lcm-spy.png)
  set_tests_properties(spy_xvfb PROPERTIES TIMEOUT 180)
endif()
