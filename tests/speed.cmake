# Speed work (issue 13): the batch's results do not depend on -j or on the
# order of the rows (worker processes, warm starts along chains of the
# sorted moves: the same bits at any -j).
add_test(NAME batch_determinism COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/batch_determinism.sh $<TARGET_FILE:rtg>
  ${CMAKE_SOURCE_DIR} 16)
set_tests_properties(batch_determinism PROPERTIES TIMEOUT 900)
# the MPI build (cmake -DRTG_MPI=ON): mpirun -n 2 and -n 3 against -j 1
if(RTG_MPI)
  add_test(NAME batch_mpi COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/batch_mpi.sh $<TARGET_FILE:rtg> ${MPIEXEC_EXECUTABLE}
    ${CMAKE_SOURCE_DIR})
  set_tests_properties(batch_mpi PROPERTIES TIMEOUT 300)
endif()
# the same for 3D moves (issue 17): the warm-start distance and the order
# count the gantry axes
add_test(NAME batch_determinism_3d COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/batch_determinism.sh $<TARGET_FILE:rtg>
  ${CMAKE_SOURCE_DIR} 0 3d)
set_tests_properties(batch_determinism_3d PROPERTIES TIMEOUT 900)
# warm starts against cold ones (rtg batch --cold): never a worse T than
# the move's own cold plan (1e-5 relative), fewer iterations in all
add_test(NAME batch_cold COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/batch_cold.sh $<TARGET_FILE:rtg> ${CMAKE_SOURCE_DIR} 60)
set_tests_properties(batch_cold PROPERTIES TIMEOUT 900)
