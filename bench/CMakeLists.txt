# bench/: the benchmark across D0 (bench.h), the module above the tuner.
add_library(rtg_bench STATIC bench.c bench3d.c plot.c)
target_include_directories(rtg_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_bench PUBLIC rtg_tuner rtg_planner rtg_fuzzy rtg_model rtg_util Threads::Threads m)
