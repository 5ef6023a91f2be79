# The real-time control executive irb140-rt (docs/executive.md).
add_library(irb140_rt_core STATIC lifecycle.c timing_stats.c rt_setup.c drive_bus.c executive.c rt_loop.c
            rt_summary.c)
target_include_directories(irb140_rt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irb140_rt_core PUBLIC irb140 Threads::Threads m)

add_library(irb140_rt_lcm STATIC lcm_bridge.c)
target_link_libraries(irb140_rt_lcm PUBLIC irb140_rt_core irb140_lcm)

add_executable(irb140-rt main.c)
target_link_libraries(irb140-rt PRIVATE irb140_rt_lcm)
set_target_properties(irb140-rt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/rt)
