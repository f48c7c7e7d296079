# Each piece of work keeps its tests in its own tests/<name>.cmake, so work
# on one module does not touch another's list.
file(GLOB RTG_TEST_LISTS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT RTG_TEST_LISTS)
foreach(f ${RTG_TEST_LISTS})
  include(${f})
endforeach()
