# tuner/: the tracking controller for planned moves and its NLopt tuning (issue 6)
add_library(rtg_tuner STATIC track.c track3d.c param.c plant_opt.c tune.c tune3d.c)
target_include_directories(rtg_tuner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_tuner PUBLIC rtg_planner rtg_fuzzy rtg_model Threads::Threads PkgConfig::NLOPT m)

# Benchmark (built, not a test): rtg_tune_bench [CASE] [-j N]
add_executable(rtg_tune_bench bench_tune.c)
target_link_libraries(rtg_tune_bench PRIVATE rtg_tuner)
# the shipped plant files (cases/plants/) are the default training and robustness plants
target_compile_definitions(rtg_tuner PRIVATE RTG_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")

# Figures (built, not a test): rtg_track_family CASE FLL PLANTS [D0LIST] [-j N] [--set KEY=VALUE]...
add_executable(rtg_track_family track_family.c)
target_link_libraries(rtg_track_family PRIVATE rtg_tuner)

# Diagnosis (built, not a test): rtg_track_trace CASE FLL PLANTS D0 PLANT [--set KEY=VALUE]...
add_executable(rtg_track_trace track_trace.c)
target_link_libraries(rtg_track_trace PRIVATE rtg_tuner)
