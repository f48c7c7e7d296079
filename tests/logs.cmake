# Crane logs: smoothing replay, rtg fit, and the planar swing damping (tests/test_logs.c)
add_executable(test_logs ${CMAKE_CURRENT_LIST_DIR}/test_logs.c)
target_link_libraries(test_logs PRIVATE rtg_model)
add_test(NAME logs_planar_damping COMMAND test_logs planar)
add_test(NAME logs_replay COMMAND test_logs replay ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME logs_cli COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/logs_cli.sh $<TARGET_FILE:rtg> $<TARGET_FILE:test_logs>
  ${CMAKE_CURRENT_BINARY_DIR}/logs_cli)
add_test(NAME logs_fit COMMAND test_logs fit ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME logs_dpar_sens COMMAND test_logs dpar)
# every allocation of rtg fit (130) on a short fit of the test log of test_logs.c (committed as
# tests/data/logs/run2hz.csv)
add_test(NAME fault_injection_fit COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh $<TARGET_FILE:rtg> fit ${CMAKE_CURRENT_LIST_DIR}/data/logs/fitcase.ini ${CMAKE_CURRENT_LIST_DIR}/data/logs/run2hz.csv
  --from 126 --set sim.rtol=1e-6 --set sim.atol=1e-8)
set_tests_properties(fault_injection_fit PROPERTIES SKIP_RETURN_CODE 77)
