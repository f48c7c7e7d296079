# rtg_fuzzy: Mamdani engine, FLL reader/writer, the thesis controller's closed loop.
add_library(rtg_fuzzy STATIC
  engine.c
  fll.c
)
target_include_directories(rtg_fuzzy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_fuzzy PUBLIC rtg_model m)
