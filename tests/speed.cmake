# Speed work (issue 13): the batch's results do not depend on -j or on the
# order of the rows (worker processes, warm starts from each worker's own
# nearest solved move).
add_test(NAME batch_determinism COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/batch_determinism.sh $<TARGET_FILE:rtg>
  ${CMAKE_SOURCE_DIR} 16)
set_tests_properties(batch_determinism PROPERTIES TIMEOUT 900)
