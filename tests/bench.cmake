# rtg bench (issue 7): a short D0 list, CSV invariants, plots
add_test(NAME bench_short COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_check.sh $<TARGET_FILE:rtg>)
