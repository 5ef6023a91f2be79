# Optional benchmark: the library against Pinocchio (PyPI package `pin`) on the same robot.
#
# Never part of the default build. Two ways in:
#   - from the project: -DIRB140_BENCH_PINOCCHIO=ON (bench/CMakeLists.txt adds this directory);
#   - on its own:       cmake -S bench/pinocchio -B build-pin -G Ninja && cmake --build build-pin
#     (builds the library from ../../lib into the same build tree).
# Configuring creates a venv under the build tree (IRB140_PIN_VENV) and pip-installs `pin`
# (IRB140_PIN_VERSION) into it, once; its wheel ships Pinocchio's headers and, through the
# cmeel packages it depends on, Boost's. Pinocchio's algorithms are compiled header-only in
# bench_pinocchio.cpp, with the compile definitions its CMake config lists; Eigen is the
# system's Eigen 3.4 (the library's), so one Eigen and one Boost are used throughout.
# Targets: bench-pinocchio (program), ctest test `pinocchio_agreement` (1e-10 on every state).
cmake_minimum_required(VERSION 3.25)

if(NOT TARGET irb140)
  # Standalone: a project of its own around the library.
  project(irb140_bench_pinocchio LANGUAGES C CXX)
  set(CMAKE_C_STANDARD 99)
  set(CMAKE_C_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter -Werror)
  get_filename_component(IRB140_PIN_TOP ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  include(${IRB140_PIN_TOP}/cmake/lib_dependencies.cmake) # what the library links
  add_subdirectory(${IRB140_PIN_TOP}/lib ${CMAKE_CURRENT_BINARY_DIR}/lib)
  enable_testing()
else()
  get_filename_component(IRB140_PIN_TOP ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
endif()

set(IRB140_PIN_VERSION "4.1.0" CACHE STRING "Version of the PyPI package pin to benchmark against")
set(IRB140_PIN_VENV "${CMAKE_CURRENT_BINARY_DIR}/pin-venv" CACHE PATH "venv that holds pin")
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)

set(_pin_py "${IRB140_PIN_VENV}/bin/python")
set(_pin_stamp "${IRB140_PIN_VENV}/.irb140-pin-${IRB140_PIN_VERSION}")
if(NOT EXISTS "${_pin_stamp}")
  message(STATUS "bench-pinocchio: creating ${IRB140_PIN_VENV} and installing pin ${IRB140_PIN_VERSION} (once)")
  execute_process(COMMAND ${Python3_EXECUTABLE} -m venv "${IRB140_PIN_VENV}" RESULT_VARIABLE _rc)
  if(_rc)
    message(FATAL_ERROR "bench-pinocchio: python3 -m venv failed (Debian: python3-venv)")
  endif()
  execute_process(COMMAND "${_pin_py}" -m pip install --quiet --disable-pip-version-check
                          "pin==${IRB140_PIN_VERSION}" RESULT_VARIABLE _rc)
  if(_rc)
    message(FATAL_ERROR "bench-pinocchio: pip install pin==${IRB140_PIN_VERSION} failed")
  endif()
  file(TOUCH "${_pin_stamp}")
endif()

# The wheel's cmeel prefix holds include/pinocchio and include/boost.
execute_process(COMMAND "${_pin_py}" -c "import cmeel, os; print(os.path.join(os.path.dirname(os.path.dirname(cmeel.__file__)), 'cmeel.prefix'))"
                OUTPUT_VARIABLE IRB140_PIN_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
if(_rc OR NOT EXISTS "${IRB140_PIN_PREFIX}/include/pinocchio/multibody.hpp"
       OR NOT EXISTS "${IRB140_PIN_PREFIX}/include/boost/version.hpp")
  message(FATAL_ERROR "bench-pinocchio: no Pinocchio/Boost headers under the venv's cmeel prefix '${IRB140_PIN_PREFIX}'")
endif()
message(STATUS "bench-pinocchio: Pinocchio headers in ${IRB140_PIN_PREFIX}/include")

add_executable(bench-pinocchio bench_pinocchio.cpp)
target_include_directories(bench-pinocchio SYSTEM PRIVATE "${IRB140_PIN_PREFIX}/include")
target_link_libraries(bench-pinocchio PRIVATE irb140 Eigen3::Eigen m)
# As Pinocchio's exported config (pinocchioTargets.cmake) asks; no template instantiation library:
# everything is compiled here, with the library's optimisation level.
target_compile_definitions(bench-pinocchio PRIVATE
  BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30 BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
  BOOST_FUSION_INVOKE_MAX_ARITY=12 NDEBUG _POSIX_C_SOURCE=200809L
  IRB140_PIN_MODEL="${IRB140_PIN_TOP}/models/irb140.yaml")
target_compile_options(bench-pinocchio PRIVATE -O3 -fno-math-errno)

add_test(NAME pinocchio_agreement COMMAND bench-pinocchio --check --states 2048)
set_tests_properties(pinocchio_agreement PROPERTIES LABELS "bench;pinocchio" TIMEOUT 120)
