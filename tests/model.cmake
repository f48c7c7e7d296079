# Model tests: invariants and independent formulations (tests/test_model.c)
add_executable(test_model ${CMAKE_CURRENT_LIST_DIR}/test_model.c ${CMAKE_CURRENT_LIST_DIR}/polar_eom_gen.c)
target_include_directories(test_model PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(test_model PRIVATE rtg_model)
foreach(t energy swing rotation polar jacobian sens converge planar adjoint states)
  add_test(NAME model_${t} COMMAND test_model ${t})
endforeach()
add_test(NAME cli_bad_inputs COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bad_inputs.sh $<TARGET_FILE:rtg> ${CMAKE_CURRENT_LIST_DIR}/data/bad)
# a hang guard: 100,000 keys parse at once (they took over 60 s, quadratic)
set_tests_properties(cli_bad_inputs PROPERTIES TIMEOUT 120)
# outputs never destroy what they replace; bad output paths cost nothing (issue 15)
add_test(NAME cli_outputs COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/outputs.sh $<TARGET_FILE:rtg> ${CMAKE_SOURCE_DIR}/cases)
set_tests_properties(cli_outputs PROPERTIES TIMEOUT 300)
# benchmark, not a test: ./build/tests/bench_model [CASE] [REPEATS]
add_executable(bench_model ${CMAKE_CURRENT_LIST_DIR}/bench_model.c)
target_link_libraries(bench_model PRIVATE rtg_model)
add_executable(test_sim ${CMAKE_CURRENT_LIST_DIR}/test_sim.c)
target_link_libraries(test_sim PRIVATE rtg_model)
add_test(NAME sim_root COMMAND test_sim root)
add_test(NAME sim_spline COMMAND test_sim spline ${CMAKE_CURRENT_BINARY_DIR})
file(GLOB RTG_SIM_CASES ${CMAKE_SOURCE_DIR}/cases/exp*.ini ${CMAKE_SOURCE_DIR}/cases/adams*.ini)
add_test(NAME sim_rk4_vs_cvodes COMMAND test_sim rk4 ${RTG_SIM_CASES})
add_test(NAME sim_erk_vs_cvodes COMMAND test_sim erk ${RTG_SIM_CASES})
# libFuzzer targets (cmake -DRTG_FUZZ=ON with clang; tests/fuzz/run.sh)
if(RTG_FUZZ)
  foreach(t case motion)
    add_executable(fuzz_${t} ${CMAKE_CURRENT_LIST_DIR}/fuzz/fuzz_${t}.c)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE rtg_model)
  endforeach()
  add_executable(fuzz_fll ${CMAKE_CURRENT_LIST_DIR}/fuzz/fuzz_fll.c)
  add_executable(fuzz_moves ${CMAKE_CURRENT_LIST_DIR}/fuzz/fuzz_moves.c)
  target_link_libraries(fuzz_fll PRIVATE rtg_fuzzy rtg_model)
  target_link_libraries(fuzz_moves PRIVATE rtg_planner rtg_model Threads::Threads)
  foreach(t fll moves)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
add_test(NAME fault_injection_simulate COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh $<TARGET_FILE:rtg>
  simulate ${CMAKE_SOURCE_DIR}/cases/ch7.ini --set sim.t_end=2 --set inputs.x_T=-0.1\ for\ 1)
set_tests_properties(fault_injection_simulate PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME signal_atomic_simulate COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_atomic.sh 0.3 $<TARGET_FILE:rtg>
  simulate ${CMAKE_SOURCE_DIR}/cases/exp6_all_motions.ini --set sim.dt_out=0.0001 --set sim.rtol=1e-11 --set sim.atol=1e-13)
add_test(NAME fault_injection_plan COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh $<TARGET_FILE:rtg>
  plan ${CMAKE_SOURCE_DIR}/cases/ch7.ini --set plan.segments=10 --set move.d0=3)
add_test(NAME fault_injection_fuzzy COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh $<TARGET_FILE:rtg>
  fuzzy ${CMAKE_SOURCE_DIR}/cases/ch7.ini --set move.d0=3 --set fuzzy.t_max=5)
# the other commands: batch, geomext and the multibody model in full; tune and
# bench (thousands of allocations repeating a few paths) the first 60 and
# then every 97th / 23rd; -j 1 because the fault counter is not thread-safe
add_test(NAME fault_injection_cables COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh $<TARGET_FILE:rtg>
  simulate ${CMAKE_SOURCE_DIR}/cases/ch7.ini --set crane.model=cables --set sim.t_end=1 --set inputs.x_T=-0.1\ for\ 1)
add_test(NAME fault_injection_geomext COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh --out-flag --json
  $<TARGET_FILE:rtg> geomext --theta-deg 20 --r 1 --l 8 --alpha-deg 30)
add_test(NAME fault_injection_batch COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh $<TARGET_FILE:rtg>
  batch ${CMAKE_CURRENT_LIST_DIR}/data/moves2.csv ${CMAKE_SOURCE_DIR}/cases/ch7.ini --set plan.segments=10 -j 1)
add_test(NAME fault_injection_tune COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh --first 60 --stride 97
  $<TARGET_FILE:rtg> tune ${CMAKE_SOURCE_DIR}/cases/tune_fast.ini --set tune.d0=3 --set tune.validation=5
  --set tune.training_plants=1 --set tune.global_maxeval=2 --set tune.local_maxeval=2 --set tune.global_population=2 -j 1)
add_test(NAME fault_injection_bench COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/fault_injection.sh --first 60 --stride 23
  $<TARGET_FILE:rtg> bench --d0 3 --no-tuned --set plan.segments=10 -j 1)
set_tests_properties(fault_injection_plan fault_injection_fuzzy fault_injection_cables fault_injection_geomext
  fault_injection_batch fault_injection_tune fault_injection_bench PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME solver_failures COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/solver_failures.sh $<TARGET_FILE:rtg> ${CMAKE_SOURCE_DIR}/cases)
# Ctrl-C / SIGTERM during the long commands leaves the previous file or a complete new one
add_test(NAME signal_atomic_simulate_link COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_atomic.sh --link 0.3 $<TARGET_FILE:rtg>
  simulate ${CMAKE_SOURCE_DIR}/cases/exp6_all_motions.ini --set sim.dt_out=0.0001 --set sim.rtol=1e-11 --set sim.atol=1e-13)
add_test(NAME signal_atomic_plan COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_atomic.sh 1 $<TARGET_FILE:rtg>
  plan ${CMAKE_SOURCE_DIR}/cases/plan_stack.ini)
add_test(NAME signal_atomic_batch COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_atomic.sh 0.6 $<TARGET_FILE:rtg>
  batch ${CMAKE_CURRENT_LIST_DIR}/data/moves12.csv ${CMAKE_SOURCE_DIR}/cases/ch7.ini)
# rtg tune on a signal writes its best controller so far: a complete file;
# signalled while planning (0.3 s) and while searching (2 s)
add_test(NAME signal_atomic_tune_planning COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_atomic.sh 0.3 $<TARGET_FILE:rtg>
  tune ${CMAKE_SOURCE_DIR}/cases/tune_fast.ini --set tune.global_maxeval=400 -j 2)
add_test(NAME signal_atomic_tune_search COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_atomic.sh 2 $<TARGET_FILE:rtg>
  tune ${CMAKE_SOURCE_DIR}/cases/tune_fast.ini --set tune.global_maxeval=400 -j 2)
add_test(NAME signal_plots_bench COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_plots.sh $<TARGET_FILE:rtg>
  bench --d0 2,6 --no-tuned -j 2)
set_tests_properties(signal_plots_bench PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME signal_atomic_bench COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_atomic.sh 1 $<TARGET_FILE:rtg>
  bench --d0 2,6,10,14 --no-tuned)
