# Benchmarks: every bench/bench_*.c(pp) is one program; `make bench` runs them all.
file(GLOB IRB140_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_library(irb140_benchutil STATIC benchutil.c)
target_link_libraries(irb140_benchutil PUBLIC irb140 m)
target_include_directories(irb140_benchutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(irb140_benchutil PUBLIC _POSIX_C_SOURCE=200809L
  IRB140_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
set(IRB140_BENCH_TARGETS "")
foreach(src ${IRB140_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "_" "-" exe ${name})
  add_executable(${exe} ${src})
  target_link_libraries(${exe} PRIVATE irb140_benchutil)
  list(APPEND IRB140_BENCH_TARGETS ${exe})
endforeach()
set(IRB140_BENCH_TARGETS ${IRB140_BENCH_TARGETS} PARENT_SCOPE)

# Against Pinocchio (PyPI `pin`, in a venv under the build tree): off by default.
option(IRB140_BENCH_PINOCCHIO "Benchmark against Pinocchio (PyPI pin, venv in the build tree)" OFF)
if(IRB140_BENCH_PINOCCHIO)
  add_subdirectory(pinocchio)
endif()
