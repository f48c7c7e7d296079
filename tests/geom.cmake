# Suspension geometry (model/geom.c, thesis ch. 3, 4) and `rtg geomext`.
add_executable(test_geom ${CMAKE_CURRENT_SOURCE_DIR}/test_geom.c)
target_link_libraries(test_geom PRIVATE rtg_model)
add_test(NAME geom_invariants COMMAND test_geom)

add_executable(test_geom_report ${CMAKE_CURRENT_SOURCE_DIR}/test_geom_report.c)
target_link_libraries(test_geom_report PRIVATE rtg_model)
add_test(NAME geom_r0_vs_general COMMAND test_geom_report)

add_test(NAME geom_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_geom_cli.sh $<TARGET_FILE:rtg>
  ${CMAKE_CURRENT_BINARY_DIR}/geom_cli_tmp)

# Benchmark (built, not a test): median time per pose of methods [a] and [b].
add_executable(bench_geom ${CMAKE_CURRENT_SOURCE_DIR}/bench_geom.c)
target_link_libraries(bench_geom PRIVATE rtg_model)
