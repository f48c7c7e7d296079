# Each module's tests live in tests/<module>.cmake so work on one module
# does not touch another's list.
foreach(mod model planner fuzzy tuner cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${mod}.cmake)
  endif()
endforeach()
