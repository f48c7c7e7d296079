# rtg bench (issue 7): a short D0 list, CSV invariants, known answers (issue 12:
# T_rigid in closed form, T_opt against tests/answers/ch7_topt.csv or the rigid
# bound), the tuned controller and the plots (missing ones fail, not skip)
add_test(NAME bench_short COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_check.sh $<TARGET_FILE:rtg>
         ${CMAKE_CURRENT_LIST_DIR}/answers/ch7_topt.csv ${CMAKE_SOURCE_DIR}/cases/tuned.fll)
