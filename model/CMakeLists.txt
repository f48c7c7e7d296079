add_library(rtg_model STATIC
  alloc.c
  crane.c
  crane_eom_gen.c
  case.c
  motion.c
  sim.c
  cvutil.c
  output.c
  geom.c
  cables.c
  util.c
)
target_include_directories(rtg_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_model PUBLIC rtg_sundials PkgConfig::GSL PkgConfig::NLOPT m)
option(RTG_FAULT_INJECTION "Let RTG_FAIL_ALLOC=N fail the Nth allocation (tests)" OFF)
if(RTG_FAULT_INJECTION)
  target_compile_definitions(rtg_model PRIVATE RTG_FAULT_INJECTION)
endif()
