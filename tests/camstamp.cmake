# The camera's frame time stamps in the 2D tracking loop (issue 16): the plant's stamps, the slow
# camera landed with camera_stamp (cases/ch7.ini's default), the same bits where no sample is late.
if(TARGET rtg_tuner)
  add_executable(test_camstamp ${CMAKE_CURRENT_SOURCE_DIR}/test_camstamp.c)
  target_link_libraries(test_camstamp PRIVATE rtg_tuner)
  add_test(NAME camstamp
           COMMAND test_camstamp ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll)
endif()
