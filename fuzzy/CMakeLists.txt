# rtg_fuzzy: Mamdani engine, FLL reader/writer, the thesis controller's closed loop.
# The shipped controller cases/thesis.fll is compiled in (fz_thesis_fll), so
# `rtg fuzzy` runs it from any directory; editing the file re-runs CMake.
set(_fll ${PROJECT_SOURCE_DIR}/cases/thesis.fll)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_fll})
file(READ ${_fll} _hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," _bytes "${_hex}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/thesis_fll.c.tmp
  "/* generated from cases/thesis.fll by fuzzy/CMakeLists.txt */\n"
  "const char *fz_thesis_fll(void);\n"
  "static const char text[] = {${_bytes} 0x00};\n"
  "const char *fz_thesis_fll(void) { return text; }\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/thesis_fll.c.tmp ${CMAKE_CURRENT_BINARY_DIR}/thesis_fll.c COPYONLY)

add_library(rtg_fuzzy STATIC
  engine.c
  fll.c
  flight.c
  fly.c
  ${CMAKE_CURRENT_BINARY_DIR}/thesis_fll.c
)
target_include_directories(rtg_fuzzy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_fuzzy PUBLIC rtg_model m)
