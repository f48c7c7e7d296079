# planner/: time-optimal trolley and hoist moves (issue 4)
add_library(rtg_planner STATIC plan.c plan_spec.c plan_moves.c ipopt_clock.c mumps_save.c ma27_ldl.c)
target_include_directories(rtg_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_planner PUBLIC rtg_model PRIVATE rtg_ipopt Threads::Threads m ${CMAKE_DL_LIBS} rtg_ldl)
target_link_libraries(rtg_planner INTERFACE Threads::Threads)

# Benchmark (built, not a test): rtg_plan_bench [CASE]
add_executable(rtg_plan_bench bench_plan.c)
target_link_libraries(rtg_plan_bench PRIVATE rtg_planner Threads::Threads m)
target_compile_definitions(rtg_plan_bench PRIVATE RTG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
