# Planner tests (issue 4). See tests/test_plan.c for what each checks.
add_executable(test_plan ${CMAKE_CURRENT_LIST_DIR}/test_plan.c)
target_link_libraries(test_plan PRIVATE rtg_planner m)
set(PLAN_CASES ${CMAKE_SOURCE_DIR}/cases)
# helper scripts, generated here so they are not picked up as test lists
set(PLAN_EXPECT ${CMAKE_CURRENT_BINARY_DIR}/plan_expect_script.cmake)
set(PLAN_BATCH ${CMAKE_CURRENT_BINARY_DIR}/plan_batch_script.cmake)
file(WRITE ${PLAN_EXPECT} [==[
# Run a command and check its exit status and stderr.
#   -DCMD="prog;arg;..." -DEXPECT_RC="1;2" -DEXPECT_RE=regex [-DOUT_FILE=f -DNOT_EXISTS=1]
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "exit ${rc}; stderr: ${err}")
list(FIND EXPECT_RC "${rc}" found)
if(found LESS 0)
  message(FATAL_ERROR "exit status ${rc}, expected one of ${EXPECT_RC}")
endif()
if(NOT err MATCHES "${EXPECT_RE}")
  message(FATAL_ERROR "stderr does not name the cause (expected /${EXPECT_RE}/)")
endif()
if(OUT_FILE AND EXISTS "${OUT_FILE}")
  message(FATAL_ERROR "${OUT_FILE} was written for a failed plan")
endif()
]==])
file(WRITE ${PLAN_BATCH} [==[
# rtg batch over cases/moves20.csv: 19 plans and one failure row.
#   -DRTG=path -DMOVES=csv -DCASE=ini -DOUT=summary.csv
file(REMOVE "${OUT}")
execute_process(COMMAND ${RTG} batch ${MOVES} ${CASE} -j 2 --out ${OUT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
message(STATUS "exit ${rc}\n${err}")
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "batch with one infeasible move: exit ${rc}, expected 1")
endif()
file(STRINGS "${OUT}" lines)
list(LENGTH lines n)
if(NOT n EQUAL 21)
  message(FATAL_ERROR "summary has ${n} lines, expected header + 20")
endif()
set(ok 0)
set(bad 0)
foreach(l ${lines})
  if(l MATCHES "^\"[^\"]*\",optimal,")
    math(EXPR ok "${ok} + 1")
  elseif(l MATCHES "^\"bad_target\",infeasible,.*trolley range")
    math(EXPR bad "${bad} + 1")
  endif()
endforeach()
if(NOT ok EQUAL 19 OR NOT bad EQUAL 1)
  message(FATAL_ERROR "summary: ${ok} optimal rows, ${bad} failure rows naming the trolley range; expected 19 and 1")
endif()
]==])


# the chapter-7 move; D0 = 18 m needs the trolley range beyond the thesis's
# +-9.1 m (ch7.ini: d0 <= 17.1 m), so that test widens it to 10.1 m
foreach(d0 2 6 10)
  add_test(NAME plan_move_d${d0} COMMAND test_plan move ${PLAN_CASES}/ch7.ini ${d0})
endforeach()
add_test(NAME plan_move_d18 COMMAND test_plan move ${PLAN_CASES}/ch7.ini 18 limits.trolley_max=10.1)
# known answers (issue 12): the hoist-limited moves against the closed-form
# rigid bound, the trolley-limited ones against tests/answers/ch7_topt.csv
# (tests/answers/ch7_topt.py: an independent collocation solve)
foreach(d0 2 4 6 8 10)
  add_test(NAME plan_rigid_d${d0} COMMAND test_plan rigid ${PLAN_CASES}/ch7.ini ${d0})
endforeach()
# (D0 = 16 m: no converged answer yet, see tests/answers/README.md)
set(PLAN_ANSWERS ${CMAKE_CURRENT_LIST_DIR}/answers/ch7_topt.csv)
foreach(d0 12 14)
  add_test(NAME plan_answer_d${d0} COMMAND test_plan answer ${PLAN_CASES}/ch7.ini ${d0} ${PLAN_ANSWERS})
endforeach()
add_test(NAME plan_answer_d18 COMMAND test_plan answer ${PLAN_CASES}/ch7.ini 18 ${PLAN_ANSWERS} limits.trolley_max=10.1)
# re-planning from states on the plan (Bellman): the rest planned again at T/4,
# T/2, 3T/4 loses at most 0.1% and never beats the answer (before the moving
# start's rigid bound, D0 = 12 m lost 2.2-5.6%: plan.h, plan_rigid_time)
foreach(d0 12 14)
  add_test(NAME plan_replan_d${d0} COMMAND test_plan replan ${PLAN_CASES}/ch7.ini ${d0} ${PLAN_ANSWERS})
endforeach()
add_test(NAME plan_pickup_d6 COMMAND test_plan move ${PLAN_CASES}/plan_pickup.ini 6)
add_test(NAME plan_jerk_d6 COMMAND test_plan move ${PLAN_CASES}/ch7.ini 6 plan.jerk_trolley=0.5 plan.jerk_hoist=0.2)
add_test(NAME plan_stack COMMAND test_plan stack ${PLAN_CASES}/plan_stack.ini)
# the clearance on a dense output (dt_out 0.01 s), and laden moves (issue 17)
add_test(NAME plan_stack_dense COMMAND test_plan stack ${PLAN_CASES}/plan_stack.ini sim.dt_out=0.01)
add_test(NAME plan_laden COMMAND test_plan stack ${PLAN_CASES}/plan_laden.ini sim.dt_out=0.01)
add_test(NAME plan_laden_3d COMMAND test_plan stack ${PLAN_CASES}/plan_laden.ini sim.dt_out=0.01 move.target_y=12
         crane.hoist_model=exact)
# yard moves over stacks (cases/yard, gen_yard.py 1000) that failed at the
# commit before the skyline guess ([plan] stack_strategy; solver failure,
# 500 iterations, in every attempt): now optimal, the clearance verified on
# the dense output, T between T_rigid and the sequential hoist-up, cross,
# lower time (test_plan stack). And a hoist-limited one whose stack the
# hoist clears on its way down at full speed (y00044): T_rigid, the rigid
# test's 5e-4 (at main a local optimum, T = 25.46 s against T_rigid 22.60 s).
set(YARD ${PLAN_CASES}/yard/yard.ini)
add_test(NAME plan_yard_stack_rigid_y00044 COMMAND test_plan rigid ${YARD} -5.7 move.target=5.7 move.cable_start=6.74
         move.cable_end=14.91 "plan.stacks=1.63 4.07 7.77")
add_test(NAME plan_yard_stack_y00416 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=14.25 move.d0=-5.7
         move.cable_start=5.04 move.cable_end=17.5 "plan.stacks=10.18 12.62 10.36")
add_test(NAME plan_yard_stack_y00579 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=8.55 move.d0=-5.7
         move.cable_start=5.80 move.cable_end=14.91 "plan.stacks=4.48 6.92 10.36")
add_test(NAME plan_yard_stack_y00736 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=2.85 move.d0=5.7
         move.cable_start=4.91 move.cable_end=14.91 "plan.stacks=4.48 6.92 10.36")
add_test(NAME plan_yard_stack_y00863 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=0 move.d0=8.55
         move.cable_start=6.49 move.cable_end=17.5 "plan.stacks=1.63 4.07 7.77; 4.48 6.92 5.18")
# a plain yard move (gen_yard.py 120 3, y00043) whose NLP crawls under BFGS
# with the dual infeasibility stuck at 1e-3 from every start: the last
# attempts (SR1, then a fifth more segments) plan it (before: solver failure)
add_test(NAME plan_yard_y00043 COMMAND test_plan move ${YARD} 11.4 move.target=5.7 move.cable_start=5.39
         move.cable_end=9.73)
# the five stack moves of gen_yard.py 1000 that hit the iteration limit in
# every attempt at the commit before Ipopt's SR1 update over stacks and the
# relief one sample step beyond the edge (plan.c): optimal, verified as above
add_test(NAME plan_yard_stack_y00199 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=14.25 move.d0=-14.25
         move.cable_start=4.38 move.cable_end=12.32
         "plan.stacks=1.63 4.07 12.95; 4.48 6.92 10.36; 7.33 9.77 10.36; 10.18 12.62 2.59")
add_test(NAME plan_yard_stack_y00294 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=14.25 move.d0=-11.4
         move.cable_start=5.76 move.cable_end=17.5 "plan.stacks=4.48 6.92 12.95; 7.33 9.77 7.77; 10.18 12.62 2.59")
add_test(NAME plan_yard_stack_y00684 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=14.25 move.d0=-11.4
         move.cable_start=4.09 move.cable_end=12.32 "plan.stacks=4.48 6.92 5.18; 7.33 9.77 12.95; 10.18 12.62 2.59")
add_test(NAME plan_yard_stack_y00830 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=17.1 move.d0=-8.55
         move.cable_start=4.78 move.cable_end=9.73 "plan.stacks=10.18 12.62 12.95; 13.03 15.47 5.18")
add_test(NAME plan_yard_stack_y00905 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=8.55 move.d0=-8.55
         move.cable_start=4.61 move.cable_end=12.32 "plan.stacks=1.63 4.07 12.95; 4.48 6.92 12.95")
# [plan] stack_plain_first (issue 13): stack moves of gen_yard.py 1000 whose
# plan without the stacks clears them (y00573: 185 iterations over stacks,
# 19 without; y00531: 154, 22), one whose plain plan passes into a stack
# (y00045: the same T, hoist-limited, but the trolley early; the stack NLP
# plans it as before, the same bits) and one not tried (y00062: a 12.95 m
# stack above both end cables' reach)
add_test(NAME plan_yard_stack_plain_first_y00573 COMMAND test_plan plainfirst ${YARD} 1 move.target=14.25 move.d0=-5.7
         move.cable_start=5.36 move.cable_end=7.14 "plan.stacks=10.18 12.62 7.77")
add_test(NAME plan_yard_stack_plain_first_y00531 COMMAND test_plan plainfirst ${YARD} 1 move.target=5.70 move.d0=11.4
         move.cable_start=4.72 move.cable_end=7.14 "plan.stacks=7.33 9.77 2.59; 10.18 12.62 7.77; 13.03 15.47 10.36")
add_test(NAME plan_yard_stack_plain_first_y00045 COMMAND test_plan plainfirst ${YARD} 0 move.target=8.55 move.d0=-8.55
         move.cable_start=4.79 move.cable_end=14.91 "plan.stacks=1.63 4.07 5.18; 4.48 6.92 5.18")
add_test(NAME plan_yard_stack_plain_first_y00062 COMMAND test_plan plainfirst ${YARD} 2 move.target=0 move.d0=14.25
         move.cable_start=4.64 move.cable_end=9.73
         "plan.stacks=1.63 4.07 12.95; 4.48 6.92 2.59; 7.33 9.77 5.18; 10.18 12.62 7.77")
# a move of gen_yard.py's 10,000 (y08345) that hit the iteration limit in
# every attempt with the barrier parameter capped ([plan] stack_mu_max): the
# retry with Ipopt's own plans it (optimal, verified as above)
add_test(NAME plan_yard_stack_y08345 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=17.1 move.d0=-14.25
         move.cable_start=6.15 move.cable_end=17.5
         "plan.stacks=4.48 6.92 2.59; 7.33 9.77 12.95; 10.18 12.62 5.18; 13.03 15.47 12.95")
# a stack move of gen_yard.py 1000 (y00622) whose line searches backtrack:
# the trial points' rows without the Jacobian (plan.c ensure_at; measured
# 198 Jacobians of 1023 row evaluations, 119 iterations; guard + 5 %)
add_test(NAME plan_yard_stack_trials_y00622 COMMAND test_plan trials ${YARD} 208 move.target=17.10 move.d0=-14.25
         move.cable_start=4.90 move.cable_end=7.14
         "plan.stacks=4.48 6.92 2.59; 7.33 9.77 10.36; 10.18 12.62 2.59; 13.03 15.47 5.18")
# moves over stacks plan no longer than the method before (main at f14e994,
# the known answers in the script) and no shorter than T_rigid
add_test(NAME plan_yard_stack_T_not_worse COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/yard_stack_T.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(plan_yard_stack_T_not_worse PROPERTIES TIMEOUT 600)
# [plan] stack_warm = 0 (yard.ini): rtg batch plans every move over stacks
# from its own cold start: the seven yard moves over one stack (a chain)
# each the same T and iterations in the batch as alone, y01050 no longer
# than MUMPS's plan (with ldl and warm chains +42.6 %)
add_test(NAME plan_yard_stack_cold COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/yard_stack_cold.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(plan_yard_stack_cold PROPERTIES TIMEOUT 600)
# [plan] stack_second_mu_max = 5e-3 (off in yard.ini): a second cold start
# per move over stacks, the lower T kept: y00454 and y00662 (one start on ldl
# +1.03 % / +1.0 % over MUMPS's answers) no longer than one start nor MUMPS
add_test(NAME plan_yard_stack_second COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/yard_stack_second.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(plan_yard_stack_second PROPERTIES TIMEOUT 600)
# [plan] stack_linear_solver = ldl (planner/ma27_ldl.c behind Ipopt's MA27
# interface): four yard moves over 1-4 stacks optimal with MUMPS and with it,
# T within 1e-5; Ipopt runs ma27 for the stack NLP with ldl only
add_test(NAME plan_yard_stack_ldl COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/yard_ldl.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR} stack)
set_tests_properties(plan_yard_stack_ldl PROPERTIES TIMEOUT 600)
# [plan] plain_linear_solver = ldl: twelve plain yard moves (warm chains of
# rtg batch) and y00043 (gen_yard.py 120 3: BFGS fails, the SR1 attempt plans
# it) optimal with MUMPS and with it, T within 1e-5; Ipopt runs ma27 for a
# plain move with ldl only
add_test(NAME plan_yard_plain_ldl COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/yard_ldl.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR} plain)
set_tests_properties(plan_yard_plain_ldl PROPERTIES TIMEOUT 600)
# [plan] stack_smin = 1e4 on yard moves over four and five stacks: optimal,
# clear of the stacks on the dense re-flight, within the limits, no longer
# than the sequential move, sway and landing re-flown
add_test(NAME plan_yard_stack_smin_y00454 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=17.10
         move.d0=-17.1 move.cable_start=6.91 move.cable_end=17.5 plan.stack_smin=10000
         "plan.stacks=1.63 4.07 10.36; 4.48 6.92 2.59; 7.33 9.77 10.36; 10.18 12.62 5.18; 13.03 15.47 5.18")
add_test(NAME plan_yard_stack_smin_y00360 COMMAND test_plan stack ${YARD} sim.dt_out=0.01 move.target=2.85
         move.d0=14.25 move.cable_start=5.30 move.cable_end=12.32 plan.stack_smin=10000
         "plan.stacks=4.48 6.92 2.59; 7.33 9.77 10.36; 10.18 12.62 5.18; 13.03 15.47 12.95")
# a guard of the iterations over stacks: five moves of gen_yard.py 1000 with
# median and high counts (1 to 5 stacks), cold: the total at most the
# measured 833 + 5 %, each optimal and no longer than measured (1e-5); on
# MUMPS, the method measured (yard.ini has stack_linear_solver = ldl)
add_test(NAME plan_yard_stack_iterations COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/yard_stack_iters.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(plan_yard_stack_iterations PROPERTIES TIMEOUT 600)
add_test(NAME plan_warm COMMAND test_plan warm ${PLAN_CASES}/ch7.ini)
add_test(NAME plan_jacobian COMMAND test_plan jacobian ${PLAN_CASES}/ch7.ini plan.segments=6 plan.samples=3)
add_test(NAME plan_jacobian_stack_jerk COMMAND test_plan jacobian ${PLAN_CASES}/plan_stack.ini
         plan.segments=6 plan.samples=3 plan.jerk_trolley=0.5 plan.jerk_hoist=0.2)
# [plan] stack_aggregate: the clearance rows' smooth minimum over a segment's samples
add_test(NAME plan_jacobian_stack_aggregate COMMAND test_plan jacobian ${PLAN_CASES}/plan_stack.ini
         plan.segments=6 plan.samples=3 plan.jerk_trolley=0.5 plan.jerk_hoist=0.2 plan.stack_aggregate=1000)
# [plan] stack_smin: one clearance row per sample for stacks apart, their
# smooth minimum (two stacks of different heights 3.5 m apart, one group;
# rho 1 1/m, so that the weights mix over metres)
add_test(NAME plan_jacobian_stack_smin COMMAND test_plan jacobian ${PLAN_CASES}/plan_stack.ini
         plan.segments=6 plan.samples=3 "plan.stacks=1.5 2.5 4; 6 7 3" plan.stack_smin=1)
# the Hessian of [plan] stack_hessian = exact (planar moves over stacks)
add_test(NAME plan_hessian_stack_jerk COMMAND test_plan hessian ${PLAN_CASES}/plan_stack.ini
         plan.segments=6 plan.samples=3 plan.jerk_trolley=0.5 plan.jerk_hoist=0.2)
add_test(NAME plan_hessian_yard_y00044 COMMAND test_plan hessian ${YARD} move.target=5.7 move.d0=-5.7
         move.cable_start=6.74 move.cable_end=14.91 "plan.stacks=1.63 4.07 7.77")
set_tests_properties(plan_hessian_yard_y00044 PROPERTIES ENVIRONMENT RTG_FD_H=1e-6)

# 3D moves (issue 17): see tests/test_plan.c for what each checks
add_test(NAME plan_3d_move COMMAND test_plan move3d ${PLAN_CASES}/plan_3d.ini)
add_test(NAME plan_3d_gantry_y COMMAND test_plan move3d ${PLAN_CASES}/ch7.ini move.target_y=10)
add_test(NAME plan_3d_yaw COMMAND test_plan move3d ${PLAN_CASES}/ch7.ini move.d0=14 move.theta_v_end_deg=5)
add_test(NAME plan_3d_gantry_x_trolley COMMAND test_plan move3d ${PLAN_CASES}/ch7.ini move.d0=14 move.gantry_d0=6
         move.target_y=20 move.theta_v_end_deg=-4)
# a move whose plan at the 0.1 s RK4 step leaves 0.7 mm of sway on the re-flight:
# with a 0.5 mm tolerance the planner must solve it again at half the step
add_test(NAME plan_3d_refine COMMAND test_plan move3d ${PLAN_CASES}/ch7.ini move.d0=14 move.target_y=20
         move.gantry_d0=6 move.sway_tolerance=0.0005)
# a start with out-of-plane swing (5 cm) or skew (1 deg): the gantry Y and the yaw
# steer them, so the plan ends with both at rest
add_test(NAME plan_3d_initial_swing COMMAND test_plan move3d ${PLAN_CASES}/plan_3d.ini initial.r_y=0.05)
add_test(NAME plan_3d_initial_skew COMMAND test_plan move3d ${PLAN_CASES}/plan_3d.ini initial.theta_s_deg=1)
# re-planning from a moving start (the gantry, trolley and hoist moving, swing and skew as
# they are) at T/4, T/2, 3T/4 of the plan: Bellman and each axis's bound from its speed
add_test(NAME plan_3d_replan COMMAND test_plan replan3d ${PLAN_CASES}/plan_3d.ini)
add_test(NAME plan_3d_replan_gantry_x COMMAND test_plan replan3d ${PLAN_CASES}/ch7.ini move.d0=14 move.gantry_d0=6
         move.target_y=20 move.theta_v_end_deg=-4)
# symmetry: trolley-limited (cable_end = 6 m: the hoist needs 8.9 s) and hoist-limited
add_test(NAME plan_3d_sym_d14 COMMAND test_plan sym ${PLAN_CASES}/ch7.ini 14 move.cable_end=6)
add_test(NAME plan_3d_sym_d8 COMMAND test_plan sym ${PLAN_CASES}/ch7.ini 8)
add_test(NAME plan_3d_combined COMMAND test_plan combined ${PLAN_CASES}/plan_3d.ini)
add_test(NAME plan_3d_cables COMMAND test_plan cables ${PLAN_CASES}/plan_3d.ini)
add_test(NAME plan_3d_jacobian COMMAND test_plan jacobian ${PLAN_CASES}/plan_3d.ini plan.segments=6 plan.samples=3)
# gantry X with a stack and jerk limits: the stack rows' relief curves so much
# that the central difference at the default step 1e-5 is off by ~8e-5
# (truncation: 7.5e-7 at 1e-6), so this one uses the step 1e-6
add_test(NAME plan_3d_jacobian_stack_jerk COMMAND test_plan jacobian ${PLAN_CASES}/plan_3d.ini plan.segments=6
         plan.samples=3 move.gantry_d0=3 plan.jerk_trolley=0.5 plan.jerk_hoist=0.2 "plan.stacks=-5 -3 2.6")
set_tests_properties(plan_3d_jacobian_stack_jerk PROPERTIES ENVIRONMENT RTG_FD_H=1e-6)

# infeasible requests: exit 1 or 2 with a message naming the cause, no plan written
set(PLAN_NOFILE ${CMAKE_CURRENT_BINARY_DIR}/plan_infeasible.csv)
function(plan_expect name re)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:rtg>;plan;${ARGN};--out;${PLAN_NOFILE}"
           "-DEXPECT_RC=1;2" "-DEXPECT_RE=${re}" -DOUT_FILE=${PLAN_NOFILE} -P ${PLAN_EXPECT})
endfunction()
plan_expect(plan_cli_target_outside "target outside the trolley range" ${PLAN_CASES}/ch7.ini --set move.target=20 --set move.d0=-10)
plan_expect(plan_cli_d18_default_range "trolley" ${PLAN_CASES}/ch7.ini --set move.d0=18)
plan_expect(plan_cli_cable_end "cable_end.*outside the cable range" ${PLAN_CASES}/ch7.ini --set move.cable_end=12)
plan_expect(plan_cli_stack_too_high "higher than the hoist can clear" ${PLAN_CASES}/ch7.ini --set "plan.stacks=3 6 7")
plan_expect(plan_cli_bad_key "plan.*segmentz|segmentz" ${PLAN_CASES}/ch7.ini --set plan.segmentz=3)
plan_expect(plan_cli_bad_stacks "stack" ${PLAN_CASES}/ch7.ini --set "plan.stacks=3 x 7")
plan_expect(plan_cli_3d_yaw_range "theta_v_end_deg" ${PLAN_CASES}/plan_3d.ini --set move.theta_v_end_deg=50)

# 3D moves file (issue 17): every move optimal (exit 0), the summary has a row each
add_test(NAME plan_batch3d COMMAND $<TARGET_FILE:rtg> batch ${PLAN_CASES}/moves3d.csv ${PLAN_CASES}/plan_3d.ini -j 2
         --out ${CMAKE_CURRENT_BINARY_DIR}/batch3d_summary.csv)
add_test(NAME plan_batch20 COMMAND ${CMAKE_COMMAND} -DRTG=$<TARGET_FILE:rtg> -DMOVES=${PLAN_CASES}/moves20.csv
         -DCASE=${PLAN_CASES}/ch7.ini -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch20_summary.csv
         -P ${PLAN_BATCH})
# a start skew nothing steers (issue 17): the plan holds for the damping, says
# so, and rtg simulate of its replay case confirms the hold
add_test(NAME plan_skew_wait COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_skew_wait.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR}/cases)
# stacks laid out along both axes (issue 17): the footprint checked in X and Y
# on rtg simulate of the replay case; a stack off the way in Y is ignored
add_test(NAME plan_block3d COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_block3d.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR}/cases)
# a block as a bay x row grid of tier counts ([plan] block_file, issue 17): the
# stacks against an independent conversion, bad cells named by file:line:column,
# and a move over cases/yard3d.ini's grid re-flown by rtg simulate clears every
# loaded cell by the margin
add_test(NAME plan_block_grid COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_block_grid.sh $<TARGET_FILE:rtg>
         $<TARGET_FILE:test_plan> ${CMAKE_SOURCE_DIR}/cases)
# the trajectory CSV's gantry rates and accelerations (issue 17) integrate to the positions
add_test(NAME plan_csv_gantry COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_csv_gantry.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR}/cases)
# jerk limits on the gantry axes (issue 17): the replay's staircase within them;
# the independent 3D re-flight with them; their Jacobian rows vs finite differences
add_test(NAME plan_jerk_gantry COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_jerk_gantry.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME plan_3d_jerk_gantry COMMAND test_plan move3d ${PLAN_CASES}/plan_3d.ini move.gantry_d0=3
         plan.jerk_gantry=0.05 plan.jerk_yaw_deg=0.3)
add_test(NAME plan_3d_jacobian_gantry_jerk COMMAND test_plan jacobian ${PLAN_CASES}/plan_3d.ini plan.segments=6
         plan.samples=3 move.gantry_d0=3 plan.jerk_gantry=0.2 plan.jerk_yaw_deg=1)
# the 3D yard example's moves over its grid (issue 17): every move optimal (exit 0)
add_test(NAME plan_batch_yard3d COMMAND $<TARGET_FILE:rtg> batch ${PLAN_CASES}/yard3d_moves.csv ${PLAN_CASES}/yard3d.ini
         -j 2 --out ${CMAKE_CURRENT_BINARY_DIR}/batch_yard3d_summary.csv)
# bay 1's two rows listed as two stacks (0.362 m apart): merged exactly, the
# same plan as the one rectangle (the commit before planned them to another
# local optimum, 22.57 s against 22.86 s, so this checks the merge, not a fix)
add_test(NAME plan_block3d_rows COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_block3d.sh $<TARGET_FILE:rtg>
         ${CMAKE_SOURCE_DIR}/cases ${CMAKE_CURRENT_LIST_DIR}/data/block3d_rows.csv)
# the planner's dense re-flight over stacks against rtg simulate of the replay at 1 ms
# (issue 17): the clearance it reports is no more than the 1 ms one (between its
# samples too), the load keeps the margin, iterations and T within measured + 5%
add_test(NAME plan_reflight_stack COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_reflight_clear.sh $<TARGET_FILE:rtg>
         ${PLAN_CASES}/plan_stack.ini "list:3 6 4.5" 69 27.36)
set_tests_properties(plan_reflight_stack PROPERTIES ENVIRONMENT "LOAD=0 0 0")
# plan_block3d.ini with the skyline guess (the yaw's nodes bounded to its end +- 1 deg
# over stacks; unbounded, the plan yawed 14.7 deg and its footprint crossed a stack's
# corner between the re-flight's samples): 443 iterations, T = 22.537 s
add_test(NAME plan_reflight_block3d COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_reflight_clear.sh $<TARGET_FILE:rtg>
         ${PLAN_CASES}/plan_block3d.ini csv:${PLAN_CASES}/block3d_stacks.csv 465 23.66)
# a yard3d move to bay 0 that failed before (row 5, "infeasible" at stack_edge 20: the
# truck lane beside bay 0's 1-tier stack in rows 1-2; then optimal with the case's
# stack_edge_retry = 100, 208 iterations in all, T = 26.617 s): with the end points'
# relief (plan.c stack_C) optimal at its first attempt, 63 iterations, T = 26.616 s, the
# load over the grid's cells (every loaded cell a stack) on the 1 ms re-flight
add_test(NAME plan_reflight_yard3d_b0 COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_reflight_clear.sh $<TARGET_FILE:rtg>
         ${PLAN_CASES}/yard3d.ini grid:${PLAN_CASES}/yard3d_block.csv 67 27.95 --set move.d0=14.25
         --set move.target_y=0)
# row 5 to bay 1 (the truck lane beside bay 1's 1-tier stack in row 1): at stack_edge 20
# the NLP's own end node violated that stack's row by 0.0732 m, every attempt failed
# (1643 iterations with max_iter 600); with the end points' relief (plan.c stack_C, C =
# 122.7 1/m for that stack) optimal with the case's max_iter, 636 iterations, T = 26.456 s;
# with the case's stack_mu_max_3d = 1e-2 (the barrier parameter capped) 129 iterations
add_test(NAME plan_reflight_yard3d_b1 COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_reflight_clear.sh $<TARGET_FILE:rtg>
         ${PLAN_CASES}/yard3d.ini grid:${PLAN_CASES}/yard3d_block.csv 136 27.78 --set move.d0=14.25
         --set move.target_y=6.5)
# r5_b4_yaw of cases/yard3d_moves.csv (row 5 of bay 0 to the truck lane of bay 4 with 1 deg
# of yaw): uncapped (stack_mu_max_3d = 0) a local optimum at T = 52.22 s (649 iterations);
# with the case's cap 26.456 s, hoist-limited as the others, 60 iterations
add_test(NAME plan_reflight_yard3d_yaw COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/plan_reflight_clear.sh $<TARGET_FILE:rtg>
         ${PLAN_CASES}/yard3d.ini grid:${PLAN_CASES}/yard3d_block.csv 63 27.78 --set move.d0=14.25
         --set move.target_y=26 --set move.theta_v_end_deg=1)
