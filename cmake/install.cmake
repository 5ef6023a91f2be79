# Install rules and the package files: `cmake --install build --prefix PREFIX` installs
#   bin/                 irb140-rt, irb140-cmd, irb140-plant, irb140-kin, irb140-sim, irb140-top, irb140-ident,
#                        irb140-dbc-gen, irb140-drive-gains, irb140-plots, irb140-spy-gui
#   lib/                 libirb140 (+ libirb140_lcm, the generated LCM C types), cmake/irb140/, pkgconfig/irb140.pc
#   include/irb140/      the library's public headers; include/irb140/lcm/ the generated LCM C headers
#   share/irb140/        models/ (with the drive EDS), trajectories/, dbc/irb140.dbc, lcm_types/*.lcm, python/ (lcm-gen Python types),
#                        java/irb140_lcmtypes.jar (when built)
# Downstream: find_package(irb140) → irb140::irb140 (and irb140::lcm), or pkg-config irb140.
# Included at the end of the top-level CMakeLists.txt, after every target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(IRB140_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/irb140)
set(IRB140_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/irb140)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/irb140 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(TARGETS irb140 EXPORT irb140Targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(IRB140_HAVE_LCM OFF)
if(TARGET irb140_lcm)
  set(IRB140_HAVE_LCM ON)
  set_target_properties(irb140_lcm PROPERTIES EXPORT_NAME lcm)
  # The generated headers: in the build tree while building, include/irb140/lcm once installed.
  set_property(TARGET irb140_lcm PROPERTY INTERFACE_INCLUDE_DIRECTORIES
    "$<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/lcm_types/c>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/irb140/lcm>")
  install(TARGETS irb140_lcm EXPORT irb140Targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_BINARY_DIR}/lcm_types/c/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/irb140/lcm
          FILES_MATCHING PATTERN "*.h")
  install(DIRECTORY ${PROJECT_BINARY_DIR}/lcm_types/python/ DESTINATION ${IRB140_SHARE_DIR}/python
          FILES_MATCHING PATTERN "*.py")
endif()
install(EXPORT irb140Targets NAMESPACE irb140:: DESTINATION ${IRB140_CMAKE_DIR})

# Daemons and tools that this build has.
foreach(prog irb140-rt irb140-plant irb140-kin irb140-sim irb140-top irb140-ident irb140-cmd irb140-dbc-gen irb140-drive-gains)
  if(TARGET ${prog})
    install(TARGETS ${prog} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
if(TARGET irb140-top)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plots/irb140_plots.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME irb140-plots)
  install(FILES ${PROJECT_SOURCE_DIR}/tools/plots/requirements.txt DESTINATION ${IRB140_SHARE_DIR}/python
          RENAME requirements-plots.txt)
endif()
if(DEFINED IRB140_SPY_JAR)
  install(FILES ${IRB140_SPY_JAR} DESTINATION ${IRB140_SHARE_DIR}/java)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/spy/irb140-spy-gui DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Data: models, programs, LCM type definitions, the CAN database.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${IRB140_SHARE_DIR}/models FILES_MATCHING PATTERN "*.yaml" PATTERN "*.eds")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/trajectories/ DESTINATION ${IRB140_SHARE_DIR}/trajectories
        FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lcm_types/ DESTINATION ${IRB140_SHARE_DIR}/lcm_types FILES_MATCHING PATTERN "*.lcm")
install(FILES ${PROJECT_SOURCE_DIR}/tools/dbc/irb140.dbc DESTINATION ${IRB140_SHARE_DIR}/dbc)

# CMake package.
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/irb140Config.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/irb140Config.cmake
  INSTALL_DESTINATION ${IRB140_CMAKE_DIR}
  PATH_VARS IRB140_SHARE_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/irb140ConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/irb140Config.cmake ${PROJECT_BINARY_DIR}/cmake/irb140ConfigVersion.cmake
        DESTINATION ${IRB140_CMAKE_DIR})

# pkg-config: irb140 (relocatable: the prefix is found from the .pc file's own place, so that
# `cmake --install --prefix` anywhere works)
file(RELATIVE_PATH IRB140_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" IRB140_PC_TO_PREFIX "${IRB140_PC_TO_PREFIX}")
# irb140 (the library), irb140-lcm (the generated LCM C types).
get_target_property(IRB140_LIB_TYPE irb140 TYPE)
if(IRB140_LIB_TYPE STREQUAL "STATIC_LIBRARY")
  set(IRB140_PC_LIBS_PRIVATE "-lstdc++ -lm")
else()
  set(IRB140_PC_LIBS_PRIVATE "-lm")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/irb140.pc.in ${PROJECT_BINARY_DIR}/cmake/irb140.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cmake/irb140.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IRB140_HAVE_LCM)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/irb140-lcm.pc.in ${PROJECT_BINARY_DIR}/cmake/irb140-lcm.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/cmake/irb140-lcm.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

# Test: install into a scratch prefix, then build a small program against it with
# find_package(irb140) and with pkg-config.
if(IRB140_BUILD_TESTS)
  add_test(NAME package_downstream
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${CMAKE_CURRENT_LIST_DIR}/test-downstream
            -DWORK=${PROJECT_BINARY_DIR}/package-test -DGENERATOR=${CMAKE_GENERATOR}
            -DHAVE_LCM=${IRB140_HAVE_LCM} "-DEXTRA_FLAGS=$<$<BOOL:${IRB140_SANITIZE}>:-fsanitize=address,undefined>"
            -P ${CMAKE_CURRENT_LIST_DIR}/test-downstream/run.cmake)
  set_tests_properties(package_downstream PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "package test passed")
endif()
