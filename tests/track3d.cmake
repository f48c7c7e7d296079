# Tests of the tracking controller on 3D moves (issue 17, tuner/track3d.c).
if(TARGET rtg_tuner)
  add_executable(test_track3d ${CMAKE_CURRENT_SOURCE_DIR}/test_track3d.c)
  target_link_libraries(test_track3d PRIVATE rtg_tuner)
  add_test(NAME track3d_planar
           COMMAND test_track3d planar ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll)
  add_test(NAME track3d_symmetry
           COMMAND test_track3d symmetry ${PROJECT_SOURCE_DIR}/cases/plan_3d.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll)
  add_test(NAME track3d_moves
           COMMAND test_track3d moves ${PROJECT_SOURCE_DIR}/cases/plan_3d.ini ${PROJECT_SOURCE_DIR}/cases/moves3d.csv
                   ${PROJECT_SOURCE_DIR}/cases/tuned.fll)
  set_tests_properties(track3d_planar track3d_symmetry track3d_moves PROPERTIES TIMEOUT 300)
endif()
