# util/: the utility layer under every module (rtg_util.h): allocator,
# clock and median, parallel-for, process pool, atomic outputs, JSON writer.
add_library(rtg_util STATIC alloc.c util.c par.c proc.c out.c json.c)
target_include_directories(rtg_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_util PUBLIC Threads::Threads m)
option(RTG_FAULT_INJECTION "Let RTG_FAIL_ALLOC=N fail the Nth allocation (tests)" OFF)
if(RTG_FAULT_INJECTION)
  target_compile_definitions(rtg_util PRIVATE RTG_FAULT_INJECTION)
endif()
