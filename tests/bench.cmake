# rtg bench (issue 7): a short D0 list, CSV invariants, known answers (issue 12:
# T_rigid in closed form, T_opt against tests/answers/ch7_topt.csv or the rigid
# bound), the tuned controller and the plots (missing ones fail, not skip)
add_test(NAME bench_short COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_check.sh $<TARGET_FILE:rtg>
         ${CMAKE_CURRENT_LIST_DIR}/answers/ch7_topt.csv ${CMAKE_SOURCE_DIR}/cases/tuned.fll)
# the 3D table (issue 17): T_rigid <= T_opt < T_seq, T_rigid and T_seq from the
# limits, saved %, T_opt against an independent rtg plan of each move
add_test(NAME bench_3d COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench3d_check.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME fault_injection_bench3d COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh --first 60 --stride 23
  $<TARGET_FILE:rtg> bench --moves3d ${CMAKE_CURRENT_LIST_DIR}/data/moves3d_short.csv --set plan.segments=10 -j 1
  --no-tuned)
# the same with the tracking controller's flights (issue 17: 2 186 allocations, a sample)
add_test(NAME fault_injection_bench3d_tuned COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh --first 40
  --stride 53 $<TARGET_FILE:rtg> bench --moves3d ${CMAKE_CURRENT_LIST_DIR}/data/moves3d_short.csv
  --set plan.segments=10 -j 1)
set_tests_properties(fault_injection_bench3d fault_injection_bench3d_tuned PROPERTIES SKIP_RETURN_CODE 77)
