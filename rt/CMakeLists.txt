# The real-time control executive (docs/executive.md).
add_library(irb140_rt_core STATIC lifecycle.c timing_stats.c rt_setup.c)
target_include_directories(irb140_rt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irb140_rt_core PUBLIC irb140 Threads::Threads m)
