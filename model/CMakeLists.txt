add_library(rtg_model STATIC
  crane.c
  crane_eom_gen.c
  case.c
  motion.c
  fit.c
  sim.c
  rk4sens.c
  cvutil.c
  output.c
  geom.c
  cables.c
)
target_include_directories(rtg_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_model PUBLIC rtg_util rtg_sundials PkgConfig::GSL PkgConfig::NLOPT m)
