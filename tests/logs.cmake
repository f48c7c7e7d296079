# Crane logs: smoothing replay, rtg fit, and the planar swing damping (tests/test_logs.c)
add_executable(test_logs ${CMAKE_CURRENT_LIST_DIR}/test_logs.c)
target_link_libraries(test_logs PRIVATE rtg_model)
add_test(NAME logs_planar_damping COMMAND test_logs planar)
