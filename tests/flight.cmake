# Tests of the flight core (fuzzy/flight.c) and plants: see tests/test_flight.c.
if(TARGET rtg_fuzzy)
  add_executable(test_flight ${CMAKE_CURRENT_LIST_DIR}/test_flight.c)
  target_link_libraries(test_flight PRIVATE rtg_fuzzy)
  add_test(NAME flight_plants COMMAND test_flight ${CMAKE_SOURCE_DIR}/cases/ch7.ini ${CMAKE_SOURCE_DIR}/cases/plants)
  # the command line: a named plant flies and reports; [fuzzy] control_period
  # gives the same landing in rtg fuzzy and rtg bench; bad plant keys exit 2
  add_test(NAME flight_cli COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/flight_cli.sh $<TARGET_FILE:rtg> ${CMAKE_SOURCE_DIR}/cases)
endif()
