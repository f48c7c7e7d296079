# Tests of fuzzy/ (the Mamdani engine, FLL, the thesis controller).
if(TARGET rtg_fuzzy)
  add_executable(test_fuzzy_engine ${CMAKE_CURRENT_SOURCE_DIR}/test_fuzzy_engine.c)
  target_link_libraries(test_fuzzy_engine PRIVATE rtg_fuzzy)
  add_test(NAME fuzzy_engine COMMAND test_fuzzy_engine ${PROJECT_SOURCE_DIR}/cases/tuned.fll)

  # fuzzylite cross-check: skipped (exit 77) when Debian's fuzzylite is absent
  add_executable(test_fuzzy_fll ${CMAKE_CURRENT_SOURCE_DIR}/test_fuzzy_fll.c)
  target_link_libraries(test_fuzzy_fll PRIVATE rtg_fuzzy)
  set(_fzl_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzzylite_check)
  file(MAKE_DIRECTORY ${_fzl_dir})
  set(_fzl "${FUZZYLITE_EXE}")
  if(NOT _fzl)
    set(_fzl "fuzzylite-NOTFOUND")
  endif()
  # the further controllers: every term type, hedge and rule form; a MATLAB
  # .fis converted by fuzzylite (`fuzzylite -i crane_matlab.fis -if fis -o
  # crane_matlab.fll -of fll -decimals 15`); the thesis with parenthesised rules
  set(_good ${CMAKE_CURRENT_SOURCE_DIR}/data/fll/good)
  add_test(NAME fuzzy_fuzzylite_crosscheck
           COMMAND test_fuzzy_fll ${PROJECT_SOURCE_DIR}/cases/thesis.fll ${_fzl} ${_fzl_dir}
                   ${_good}/all_terms.fll ${_good}/crane_matlab.fll ${_good}/thesis_parens.fll)
  set_tests_properties(fuzzy_fuzzylite_crosscheck PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

  # malformed FLL: expected line and message, one test per file
  add_executable(test_fuzzy_badfll ${CMAKE_CURRENT_SOURCE_DIR}/test_fuzzy_badfll.c)
  target_link_libraries(test_fuzzy_badfll PRIVATE rtg_fuzzy)
  file(GLOB _bad_fll ${CMAKE_CURRENT_SOURCE_DIR}/data/fll/*.fll)
  foreach(f ${_bad_fll})
    get_filename_component(n ${f} NAME_WE)
    add_test(NAME fuzzy_badfll_${n} COMMAND test_fuzzy_badfll ${f})
  endforeach()
endif()

if(TARGET rtg_fuzzy)
  # closed loop on the ch. 7 task: the D0 table, limits, determinism
  add_executable(test_fuzzy_fly ${CMAKE_CURRENT_SOURCE_DIR}/test_fuzzy_fly.c)
  target_link_libraries(test_fuzzy_fly PRIVATE rtg_fuzzy)
  add_test(NAME fuzzy_closed_loop COMMAND test_fuzzy_fly ${PROJECT_SOURCE_DIR}/cases/ch7.ini)
  set_tests_properties(fuzzy_closed_loop PROPERTIES TIMEOUT 300)

  # the benchmark program (not a test): build/tests/bench_fuzzy cases/ch7.ini
  add_executable(bench_fuzzy ${CMAKE_CURRENT_SOURCE_DIR}/bench_fuzzy.c)
  target_link_libraries(bench_fuzzy PRIVATE rtg_fuzzy)

  # rtg fuzzy: malformed FLL exits 2 with file:line; a good run exits 0 and
  # writes its JSON; an unreachable tolerance exits 1
  foreach(n unknown_term arity order keyword)
    add_test(NAME fuzzy_cli_badfll_${n}
             COMMAND ${CMAKE_COMMAND} -DRTG=$<TARGET_FILE:rtg> -DCASE=${PROJECT_SOURCE_DIR}/cases/ch7.ini
                     -DFIS=${CMAKE_CURRENT_SOURCE_DIR}/data/fll/${n}.fll -DMODE=bad
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fuzzy_cli_${n}
                     -P ${PROJECT_SOURCE_DIR}/fuzzy/cli_check.cmake)
  endforeach()
  add_test(NAME fuzzy_cli_land
           COMMAND ${CMAKE_COMMAND} -DRTG=$<TARGET_FILE:rtg> -DCASE=${PROJECT_SOURCE_DIR}/cases/ch7.ini
                   -DFIS=${PROJECT_SOURCE_DIR}/cases/thesis.fll -DMODE=land
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fuzzy_cli_land
                   -P ${PROJECT_SOURCE_DIR}/fuzzy/cli_check.cmake)
  # fuzzylite's own syntax flies: the MATLAB-converted controller, the
  # thesis controller with parenthesised rules (D0 = 4 m, landing within 25 mm)
  foreach(n crane_matlab thesis_parens)
    add_test(NAME fuzzy_cli_land_${n}
             COMMAND ${CMAKE_COMMAND} -DRTG=$<TARGET_FILE:rtg> -DCASE=${PROJECT_SOURCE_DIR}/cases/ch7.ini
                     -DFIS=${CMAKE_CURRENT_SOURCE_DIR}/data/fll/good/${n}.fll -DMODE=land
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fuzzy_cli_land_${n}
                     -P ${PROJECT_SOURCE_DIR}/fuzzy/cli_check.cmake)
  endforeach()
  add_test(NAME fuzzy_cli_miss
           COMMAND ${CMAKE_COMMAND} -DRTG=$<TARGET_FILE:rtg> -DCASE=${PROJECT_SOURCE_DIR}/cases/ch7.ini
                   -DFIS=${PROJECT_SOURCE_DIR}/cases/thesis.fll -DMODE=miss
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fuzzy_cli_miss
                   -P ${PROJECT_SOURCE_DIR}/fuzzy/cli_check.cmake)
endif()
