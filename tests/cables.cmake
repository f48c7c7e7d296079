# Four-cable multibody reference model tests (tests/test_cables.c)
add_executable(test_cables ${CMAKE_CURRENT_LIST_DIR}/test_cables.c)
target_link_libraries(test_cables PRIVATE rtg_model)
foreach(t hang energy swing yaw hoist extension adams)
  add_test(NAME cables_${t} COMMAND test_cables ${t} ${CMAKE_SOURCE_DIR}/cases)
endforeach()
# simulate --set crane.model=cables end to end: the CSV has the tension columns
add_test(NAME cables_cli COMMAND $<TARGET_FILE:rtg> simulate ${CMAKE_SOURCE_DIR}/cases/adams1_trolley_gantry.ini
  --set crane.model=cables --set sim.t_end=2)
set_tests_properties(cables_cli PROPERTIES PASS_REGULAR_EXPRESSION "^t,x_v,y_v,theta_v,x_T,l,r_x,r_y,theta_s,x_s,y_s,z_s,v_x_T,a_x_T,v_l,a_l,T1,T2,T3,T4\n0.000000,.*,24[0-9][0-9][0-9][.][0-9]*\n0.050000,")
# benchmark, not a test: ./build/tests/bench_cables [CASE] [REPEATS]
add_executable(bench_cables ${CMAKE_CURRENT_LIST_DIR}/bench_cables.c)
target_link_libraries(bench_cables PRIVATE rtg_model)
