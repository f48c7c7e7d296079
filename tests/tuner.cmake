# Tests of tuner/ (issue 6): the tracking controller and its tuning.
if(TARGET rtg_tuner)
  add_executable(test_tune ${CMAKE_CURRENT_SOURCE_DIR}/test_tune.c)
  target_link_libraries(test_tune PRIVATE rtg_tuner)
  set(_tune_dir ${CMAKE_CURRENT_BINARY_DIR}/tune_check)
  file(MAKE_DIRECTORY ${_tune_dir})
  add_test(NAME tune_params COMMAND test_tune params)
  # the shipped tuned controller on validation moves and perturbed plants
  add_test(NAME tune_validation
           COMMAND test_tune validate ${PROJECT_SOURCE_DIR}/cases/tune_ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll)
  # a short tuning: repeatable with a seed, reload reproduces the report
  add_test(NAME tune_seed_reload COMMAND test_tune seed ${PROJECT_SOURCE_DIR}/cases/tune_fast.ini ${_tune_dir})
  # the same with the 2D damping re-plan in the loop (kept prototypes shared by the threads)
  file(MAKE_DIRECTORY ${_tune_dir}/replan)
  add_test(NAME tune_seed_replan
           COMMAND test_tune seed ${CMAKE_CURRENT_SOURCE_DIR}/data/tune_fast_replan.ini ${_tune_dir}/replan)
  # rtg tune / rtg fuzzy front end, resume, SIGINT
  add_test(NAME tune_cli
           COMMAND test_tune cli $<TARGET_FILE:rtg> ${PROJECT_SOURCE_DIR}/cases/tune_fast.ini ${_tune_dir})
  # the loop's touch-down law and camera delay (issue 16)
  add_test(NAME tune_loop
           COMMAND test_tune loop ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll)
  # the 2D re-plan's warm starts (the rest of the reference, its prototype) against the cold re-plan
  add_test(NAME tune_replan_warm COMMAND test_tune replan_warm ${PROJECT_SOURCE_DIR}/cases/ch7.ini)
  # the shipped random combinations of plants are what their generator writes: the yardstick
  # (cases/plants/mix.list, seed 1), the combinations trained on (train_mix, seed 2) and the
  # multi-start's selection plants (select_mix, seed 3)
  add_test(NAME plants_mix_generated
           COMMAND bash -c "d=$(mktemp -d) && p=${PROJECT_SOURCE_DIR}/cases/plants && python3 $p/gen_mix.py 24 1 $d >/dev/null && python3 $p/gen_mix.py 16 2 $d train_mix >/dev/null && python3 $p/gen_mix.py 16 3 $d select_mix >/dev/null && r=0; for s in mix train_mix select_mix; do diff -r $d/$s $p/$s && diff $d/$s.list $p/$s.list || r=1; done; rm -rf $d; exit $r")
  # the damping bank's own disturbance pole (damp_bank_disturbance): a damping error under wind and delay
  add_test(NAME tune_bank_disturbance
           COMMAND test_tune bank ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/plants/mix/mix_07.ini)
  # replan_damping_late: a late damping re-plan refused (the untuned controller, combined_strong 12 m)
  add_test(NAME tune_bank_late
           COMMAND test_tune bank_late ${PROJECT_SOURCE_DIR}/cases/ch7.ini
                   ${PROJECT_SOURCE_DIR}/cases/plants/family/combined_strong.ini ${PROJECT_SOURCE_DIR}/cases/plants/mix/mix_07.ini)
  # damp_bank_wind: the second bank's estimate once a wind is seen (mix_07 lands); nominal and tuning flights the same bits
  add_test(NAME tune_bank_wind
           COMMAND test_tune bank_wind ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix/mix_07.ini ${PROJECT_SOURCE_DIR}/cases/tune_ch7.ini)
  # damp_bank_wind_ratio: the wind bank settles at a looser ratio far from the plan (mix_03 lands at 3 m); nominal and
  # windless flights the same bits, the tuning's case cannot set it
  add_test(NAME tune_bank_wind_ratio
           COMMAND test_tune bank_wind_ratio ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix/mix_03.ini ${PROJECT_SOURCE_DIR}/cases/plants/mix/mix_11.ini
                   ${PROJECT_SOURCE_DIR}/cases/tune_ch7.ini)
  # the re-plan counters (fz_fly_result.nreplan, nreplan_fail): a damping re-plan that fails in Ipopt late in the move
  add_test(NAME tune_replan_count
           COMMAND test_tune replan_count ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/family/combined_mild.ini)
  # damp_bank_rate's observer gains: the poles placed
  add_test(NAME tune_bank_rate_gains COMMAND test_tune bank_rate_gains)
  # the drives' lags estimated in flight (drive_lag_max): the bank on a synthetic drive, lag-free flights the same bits
  add_test(NAME tune_drive_lag
           COMMAND test_tune lag ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/tune_ch7.ini)
  # replan_behind: a lagged trolley cruising behind re-plans once and leads its lag (mix_02, mix_24 15 m land); nominal and tuning flights the same bits
  add_test(NAME tune_replan_behind
           COMMAND test_tune behind ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix ${PROJECT_SOURCE_DIR}/cases/tune_ch7.ini)
  # replan_behind_damping: replan_behind's re-plan at the damping bank's best candidate (mix_11 12 / 15 m land, missed without)
  add_test(NAME tune_behind_damping
           COMMAND test_tune behind_damping ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # replan_behind_keep: the re-plans after replan_behind's at its margin (mix_12 12 m lands, missed without)
  add_test(NAME tune_behind_keep
           COMMAND test_tune behind_keep ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # replan_behind_lag: a re-plan before replan_behind's made as it where a 0.2 s trolley lag is found (mix_15 12 m lands, missed without)
  add_test(NAME tune_behind_lag
           COMMAND test_tune behind_lag ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # replan_damping_lag: the damping re-plan refused where a 0.1 s trolley lag is found and the estimate explains
  # the swing no better than 0.02 (mix_19 12 m lands, missed without; mix_17 3 m and the nominal the same bits)
  add_test(NAME tune_damping_lag
           COMMAND test_tune damping_lag ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # damp_bank_wind_edge: the wind bank's looser settling takes the range's end, x4 (mix_03 7 m lands, missed
  # without; the nominal the same bits)
  add_test(NAME tune_bank_wind_edge
           COMMAND test_tune bank_wind_edge ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # damp_bank_wind_drive: the wind bank's looser settling (ratio 0.16 and its edge) only while both drives' gains
  # are estimated at 0.95 or more (select_mix_02 7 m, its hoist lag read as damping: -226.90 mm without, the flight
  # without the ratio with; mix_03 7 m and the nominal the same bits)
  add_test(NAME tune_bank_wind_drive
           COMMAND test_tune bank_wind_drive ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix
                   ${PROJECT_SOURCE_DIR}/cases/plants/select_mix/select_mix_02.ini)
  # damp_bank_low_ratio: the first damping bank settles at 0.6 where its estimate is x0.75 the plan or less and its
  # residue the camera's noise (mix_11 3 / 7 m land, missed without; mix_19 12 m and the nominal the same bits)
  add_test(NAME tune_bank_low
           COMMAND test_tune bank_low ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # replan_hoist_fit: a re-plan takes the hoist's gain estimate only where its fit leaves under 0.05 (train_mix_12 3 /
  # 12 m, a 0.24 s hoist lag read as a 0.7 gain, late without it, 0.987 / 0.974 T_opt with it; train_mix_08 12 m and the
  # nominal the same bits)
  add_test(NAME tune_hoist_fit
           COMMAND test_tune hoist_fit ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train_mix)
  # touchdown_lead_damped: the lead also after a damping re-plan that ends on time where the cable bank's best candidate
  # reads the cable 0.05 m long or more (train_mix_08 / _09 3 m, a cable read 76 / 61 mm long, late without it, 1.0257 /
  # 1.0115 T_opt with it; the nominal the same bits)
  add_test(NAME tune_lead_damped
           COMMAND test_tune lead_damped ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train_mix)
  # damp_bank_calm: no wind seen, the second damping bank's estimate taken where the first's best candidate, one step
  # off a damping between two candidates, leaves less than 0.2 (train_mix_10 12 / 15 m and a D_r x1.292 land, missed
  # without; mix_05 12 m and the nominal the same bits)
  add_test(NAME tune_bank_calm
           COMMAND test_tune bank_calm ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train_mix ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # damp_bank_wind_low: the wind seen, the second damping bank settles also at 0.15 for an estimate x0.75 the plan or
  # less (select_mix_06 7 m -77.96 -> -17.88 mm, 15 m lands, missed without; the nominal the same bits)
  add_test(NAME tune_bank_wind_low
           COMMAND test_tune bank_wind_low ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/select_mix)
  # replan_wind_eq_late: a damping re-plan under a wind refused late (replan_damping_late) tried about the wind's
  # equilibrium (select_mix_13 12 / 15 m +92.11 / +98.34 -> -17.59 / -5.05 mm; select_mix_02 3 m, its retry 0.041 T
  # late, and the nominal the same bits)
  add_test(NAME tune_wind_eq_late
           COMMAND test_tune wind_eq_late ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/select_mix)
  # replan_hoist_curve: a re-plan failed with the hoist past its braking curve tried from its rate cut to 0.99 of the
  # curve (select_mix_16 3 m +38.03 -> -8.50 mm, combined_mild 3 m -21.47 -> +0.93 mm; the nominal the same bits)
  add_test(NAME tune_hoist_curve
           COMMAND test_tune hoist_curve ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/select_mix ${PROJECT_SOURCE_DIR}/cases/plants/family/combined_mild.ini)
  # replan_damping_hoist: a damping re-plan of a lagged hoist planned at 0.75 of its limit (train_mix_15 12 m
  # +70.17 -> -0.78 mm; train_mix_06 12 m, no hoist lag, and the nominal the same bits)
  add_test(NAME tune_damping_hoist
           COMMAND test_tune damping_hoist ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train_mix)
  # replan_start_clamp: a re-plan's start past a drive's speed limit taken at it (the planner refused it:
  # train_mix_01 15 m's failed re-plan made, +15.12 -> +0.25 mm; select_mix_02 7 m 1 -> 0 failed; the nominal the
  # same bits)
  add_test(NAME tune_start_clamp
           COMMAND test_tune start_clamp ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train_mix ${PROJECT_SOURCE_DIR}/cases/plants/select_mix)
  # replan_hoist_lag: a hoist lag (its gain refused by replan_hoist_fit) re-planned at 0.85 of the hoist's limit
  # (select_mix_06 3 / 7 m -46.58 / -61.41 -> -11.45 / -16.31 mm; the nominal the same bits)
  add_test(NAME tune_hoist_lag
           COMMAND test_tune hoist_lag ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/select_mix)
  # obs_slow_bandwidth: a camera found slow and noisy, the loop's swing and wind inputs from a second observer at
  # 1.5 rad/s (train_mix_13 12 / 15 m +29.16 / +33.45 -> +8.65 / +13.01 mm, missed without; train_mix_08 at every
  # period, train_mix_06 quiet at 10 Hz and the nominal the same bits)
  add_test(NAME tune_slow_noise
           COMMAND test_tune slow_noise ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train_mix)
  # obs_slow_early: a noise read under 7 mm at 2 s read again at 4 s (select_mix_12's 7.5 mm read 4.4 at 2 s, taken at
  # 4 s: 12 m +16.29 -> +18.10 mm; train_mix_13 12 / 15 m +8.65 / +13.01 -> +6.89 / +12.45 mm; train_mix_06 and the
  # nominal the same bits)
  add_test(NAME tune_slow_early
           COMMAND test_tune slow_early ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train_mix ${PROJECT_SOURCE_DIR}/cases/plants/select_mix)
  # replan_brake: a trolley 1.4 % weak (train_mix_16, under replan_gain's 0.06) re-planned in the final braking at the
  # limit: 12 / 15 m +20.24 / +32.97 mm -> -0.00 / -0.00 mm at 1.0044 / 1.0035 T_opt (cases/ch7.ini); off, 15 m misses
  # by more than 31 mm; the nominal at 12 m the same bits either way
  add_test(NAME tune_replan_brake
           COMMAND bash -c "t=$<TARGET_FILE:rtg_track_trace> && c=${PROJECT_SOURCE_DIR}/cases && p=$c/plants && \
                   for d in 12 15; do $t $c/ch7.ini $c/tuned.fll $p/train_mix.list $d train_mix_16 | tail -1 | \
                   awk '{e=$6+0; r=$9+0; print; ok = $1 == \"train_mix_16\" && e < 1 && e > -1 && r < 1.05} END {exit !ok}' || exit 1; done && \
                   $t $c/ch7.ini $c/tuned.fll $p/train_mix.list 15 train_mix_16 --set tune.replan_brake=0 | tail -1 | \
                   awk '{e=$6+0; print; ok = $1 == \"train_mix_16\" && e > 31} END {exit !ok}' && \
                   a=$($t $c/ch7.ini $c/tuned.fll $p/train.list 12 nominal | tail -1) && \
                   b=$($t $c/ch7.ini $c/tuned.fll $p/train.list 12 nominal --set tune.replan_brake=0 | tail -1) && \
                   echo $a && test \"$a\" = \"$b\"")
  # touchdown_lead: the hoist's reference creeps from T - 0.5 s after a late re-plan (mix_09 12 m, mix_22 15 m, a cable
  # read long, land by 1.05 T_opt, late without; the nominal's landing the known answer, with the gate the same bits)
  add_test(NAME tune_touchdown_lead
           COMMAND test_tune touchdown_lead ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # replan_arrive: after a damping re-plan the hoist arrives at 0.12 m/s over the re-plan's last 3 s (mix_05 15 m, the
  # cable read 54 mm short, lands, +88.97 mm without; mix_06 3 m and the nominal the same bits)
  add_test(NAME tune_replan_arrive
           COMMAND test_tune replan_arrive ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/mix)
  # replan_wind_eq: a re-plan failed in Ipopt (the wind in the model, D_r x2-3) planned about the wind's equilibrium
  # (select_mix_13 3 m lands, missed without; the late retries refused: mix_03, combined_strong 3 m the same bits)
  # (one entry per plant: the re-plans Ipopt refuses are most of its time, 74 s plain, 490 s under ASan)
  foreach(part mix_03 combined_strong select_mix_13)
    add_test(NAME tune_wind_eq_${part}
             COMMAND test_tune wind_eq ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                     ${PROJECT_SOURCE_DIR}/cases/plants/mix ${PROJECT_SOURCE_DIR}/cases/plants/family/combined_strong.ini
                     ${PROJECT_SOURCE_DIR}/cases/plants/select_mix/select_mix_13.ini ${part})
  endforeach()
  # the move planned on the plant itself (tune_plant_T_opt) against the plant written as model keys
  add_test(NAME tune_plant_opt COMMAND test_tune plant_opt ${PROJECT_SOURCE_DIR}/cases/ch7.ini)
  # the 2D gain re-plan (replan_gain): the weak drives land; nominal, lag and tuning flights the same bits
  add_test(NAME tune_replan_gain
           COMMAND test_tune gain ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/tune_ch7.ini)
  # the 2D cable offset's re-plan (replan_cable): the offset estimated, cable_long/short land; nominal the same bits
  add_test(NAME tune_replan_cable
           COMMAND test_tune cable ${PROJECT_SOURCE_DIR}/cases/ch7.ini ${PROJECT_SOURCE_DIR}/cases/tuned.fll
                   ${PROJECT_SOURCE_DIR}/cases/plants/train/swing0_0.05m.ini)
  # replan_wind's smoothing (tune_wind_smooth): exact on a ramp and a constant
  add_test(NAME tune_wind_smooth COMMAND test_tune wind_smooth)
  set_tests_properties(tune_validation tune_seed_reload tune_cli PROPERTIES TIMEOUT 240)
endif()
# benchmark, not a test (issue 13): bash tests/bench_sim.sh (runs build/tests/bench_sim and a batch)
if(TARGET rtg_tuner)
  add_executable(bench_sim ${CMAKE_CURRENT_SOURCE_DIR}/bench_sim.c)
  target_link_libraries(bench_sim PRIVATE rtg_tuner)
endif()
