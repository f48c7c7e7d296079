#!/usr/bin/env bash
# Bad-input cases: each tests/data/bad/*.ini names the error it must give in
# a "; expect: TEXT" line. rtg simulate must exit with status 2, print TEXT
# (file:line and what is wrong) on stderr, and write nothing under --out.
# A few --set errors are checked the same way. Usage: bad_inputs.sh RTG DIR
set -u
rtg=$1
dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # name expected_text command...
    local name=$1 want=$2
    shift 2
    "$@" --out "$tmp/out.csv" >/dev/null 2>"$tmp/err"
    local rc=$?
    local msg
    msg=$(cat "$tmp/err")
    if [ "$rc" -ne 2 ]; then
        echo "FAIL $name: exit status $rc, expected 2 ($msg)"; fail=$((fail + 1))
    elif ! grep -qF -- "$want" "$tmp/err"; then
        echo "FAIL $name: stderr '$msg' lacks '$want'"; fail=$((fail + 1))
    elif ls "$tmp" | grep -q out.csv; then
        echo "FAIL $name: an output file was written"; fail=$((fail + 1))
    else
        echo "ok   $name: $msg"; pass=$((pass + 1))
    fi
    rm -f "$tmp"/out.csv*
}
for f in "$dir"/*.ini; do
    want=$(sed -n 's/^; expect: //p' "$f")
    check "$(basename "$f")" "$want" "$rtg" simulate "$f"
done
good="$dir/../../../cases/ch7.ini"
check "--set unknown key" "--set sim.tend: unknown key" "$rtg" simulate "$good" --set sim.tend=3
check "--set bad value" "--set crane.damping_r: must not be negative" "$rtg" simulate "$good" --set crane.damping_r=-1
check "--set bad plan.stack_strategy" "--set plan.stack_strategy: expected skyline or plain, got 'fast'" \
    "$rtg" plan "$good" --set plan.stack_strategy=fast
check "--set bad plan.stack_mu_max" "--set plan.stack_mu_max: must be 0 (Ipopt's own) or in [1e-9, 1e5]" \
    "$rtg" plan "$good" --set plan.stack_mu_max=-1
check "--set bad plan.stack_mu_max_3d" "--set plan.stack_mu_max_3d: must be 0 (Ipopt's own) or in [1e-9, 1e5]" \
    "$rtg" plan "$good" --set plan.stack_mu_max_3d=1e6
check "--set bad plan.stack_edge_retry" "--set plan.stack_edge_retry: must be 0 (off) or in (0, 1e4] 1/m" \
    "$rtg" plan "$good" --set plan.stack_edge_retry=-1
check "--set bad plan.stack_linear_solver" "--set plan.stack_linear_solver: expected mumps or ldl, got 'ma57'" \
    "$rtg" plan "$good" --set plan.stack_linear_solver=ma57
check "--set bad plan.plain_linear_solver" "--set plan.plain_linear_solver: expected mumps or ldl, got 'ma27'" \
    "$rtg" plan "$good" --set plan.plain_linear_solver=ma27
check "--set bad plan.stack_warm" "--set plan.stack_warm: must be 0 or 1" \
    "$rtg" plan "$good" --set plan.stack_warm=2
check "--set bad plan.stack_second_mu_max" "--set plan.stack_second_mu_max: must be 0 (off) or in [1e-9, 1e5]" \
    "$rtg" plan "$good" --set plan.stack_second_mu_max=-1
check "--set bad plan.stack_skyline_3d" "--set plan.stack_skyline_3d: must be 0 or 1" \
    "$rtg" plan "$good" --set plan.stack_skyline_3d=2
check "--set malformed" "expected section.key=value" "$rtg" simulate "$good" --set damping_r=1
check "--set trolley out of range" "--set move.d0: trolley start x_T = 10 m" "$rtg" simulate "$good" --set move.d0=18
check "3D controller with a known camera delay (2D only)" "has no damp_adapt, camera_delay" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.camera_delay=0.1
check "3D controller with the drive lags (2D only)" "has no drive_lag_max (2D only: give 0)" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.drive_lag_max=0.4
check "3D controller with replan_behind (2D only)" "has no replan_behind (2D only: give 0)" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_behind=0.1
check "replan_behind out of range" "replan_behind: must be 0 (off) or in (0, 10] m, got -1" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_behind=-1
check "replan_behind_margin out of range" "replan_behind_margin: must be in (0, 1], got 1.5" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_behind_margin=1.5
check "replan_behind_damping out of range" "replan_behind_damping: must be 0 (off) or in (0, 1), got 1" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_behind_damping=1
check "replan_behind_keep not 0 or 1" "replan_behind_keep: must be 0 (off) or 1 (on), got 0.5" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_behind_keep=0.5
check "replan_behind_lag out of range" "replan_behind_lag: must be 0 (off) or in (0, 0.4] s, got 0.5" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_behind_lag=0.5
check "replan_damping_lag out of range" "replan_damping_lag: must be 0 (off) or in (0, 0.4] s, got 0.5" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_damping_lag=0.5
check "replan_damping_lag_ratio out of range" "replan_damping_lag_ratio: must be 0 (off) or in (0, 0.1), got 0.1" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_damping_lag_ratio=0.1
check "touchdown_lead out of range" "touchdown_lead: must be 0 (off) or in (0, 2] s, got 3" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.touchdown_lead=3
check "touchdown_lead_late out of range" "touchdown_lead_late: must be 0 (always) or in (0, 0.5], got 0.6" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.touchdown_lead_late=0.6
check "touchdown_lead out of range (3D)" "touchdown_lead: must be 0 (off) or in (0, 2] s, got 3" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.touchdown_lead=3
check "replan_arrive out of range" "replan_arrive: must be 0 (off) or in [0.01, 0.2] m/s, got 0.3" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_arrive=0.3
check "replan_wind_eq_min out of range (3D case)" "replan_wind_eq_min: must be 0 (off) or in (0, 1] m/s^2, got 2" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_wind_eq_min=2
check "replan_arrive out of range (3D case)" "replan_arrive: must be 0 (off) or in [0.01, 0.2] m/s, got 0.005" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_arrive=0.005
check "replan_wind_eq not 0, 1 or 2" "replan_wind_eq: must be 0 (off), 1 (on) or 2 (a failed re-plan's retry), got 3" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_wind_eq=3
check "replan_wind_eq_late out of range" "replan_wind_eq_late: must be 0 (off) or in (0, 0.2], got 0.3" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_wind_eq_late=0.3
check "replan_wind_eq_late without replan_wind_eq = 2" "replan_wind_eq_late: needs replan_wind_eq = 2 and replan_damping_late > 0" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_wind_eq_late=0.04 --set tune.replan_wind_eq=1
check "replan_start_clamp not 0 or 1" "replan_start_clamp: must be 0 (off) or 1 (on), got 0.5" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_start_clamp=0.5
check "replan_hoist_lag out of range" "replan_hoist_lag: must be 0 (off) or in [0.5, 1), got 1" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_hoist_lag=1
check "replan_hoist_lag without replan_hoist_fit" "replan_hoist_lag: needs replan_hoist_fit > 0" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_hoist_lag=0.9 --set tune.replan_hoist_fit=0
check "replan_hoist_curve out of range" "replan_hoist_curve: must be 0 (off) or in (0, 1], got 1.5" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_hoist_curve=1.5
check "replan_damping_hoist out of range" "replan_damping_hoist: must be 0 (off) or in (0, 1], got 1.2" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.replan_damping_hoist=1.2
check "drive_lag_max out of range" "drive_lag_max: must be 0 (off) or in (0, 1] s, got 2" "$rtg" fuzzy "$dir/../../../cases/ch7.ini" --set tune.drive_lag_max=2
check "--set bad tune.replan_gain" "replan_gain: must be 0 (never) or in (0, 0.5]" "$rtg" fuzzy "$good" --set tune.replan_gain=-0.1
check "--set bad tune.damp_bank_disturbance" "damp_bank_disturbance: must be 0 (the observer's pole) or in (0, 20] rad/s, got 30" "$rtg" fuzzy "$good" --set tune.damp_bank_disturbance=30
check "--set bad tune.damp_bank_wind" "damp_bank_wind: must be 0 (from the start) or in (0, 10] m/s^2, got -1" "$rtg" fuzzy "$good" --set tune.damp_bank_wind=-1
check "--set bad tune.replan_damping_iso" "replan_damping_iso: must be 0 (off) or in (0, 1] (a ratio), got 2" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_damping_iso=2
check "--set bad tune.replan_end_late" "replan_end_late: must be 0 (none refused) or in (0, 1], got 2" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_end_late=2
check "--set bad tune.touchdown_lead_calm" "touchdown_lead_calm: must be 0 (off) or 1 (on), got 0.5" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.touchdown_lead_calm=0.5
check "--set bad tune.wind_offset_lead" "wind_offset_lead: must be 0 (off) or in (0, 5] s, got 6" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.wind_offset_lead=6
check "replan_damping_iso without replan_damping" "replan_damping_iso: needs replan_damping > 0" "$rtg" fuzzy "$good" --set tune.replan_damping_iso=0.5 --set tune.replan_damping=0 --set tune.damp_bank_low_ratio=0
check "damp_bank_wind without its pole" "damp_bank_wind: needs damp_bank_disturbance > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_disturbance=0
check "--set bad tune.damp_bank_wind_ratio" "damp_bank_wind_ratio: must be 0 (off) or in (0.1, 1), got 0.05" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_ratio=0.05
check "--set bad tune.damp_bank_wind_edge" "damp_bank_wind_edge: must be 0 (off) or 1, got 2" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_edge=2
check "damp_bank_wind_edge without its ratio" "damp_bank_wind_edge: needs damp_bank_wind_ratio > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_edge=1 --set tune.damp_bank_wind_ratio=0 --set tune.damp_bank_wind_drive=0
check "--set bad tune.damp_bank_wind_drive" "damp_bank_wind_drive: must be 0 (off) or in (0, 1] (a drive gain), got 1.5" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_drive=1.5
check "damp_bank_wind_drive without its ratio" "damp_bank_wind_drive: needs damp_bank_wind_ratio > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_drive=0.95 --set tune.damp_bank_wind_ratio=0 --set tune.damp_bank_wind_edge=0
check "damp_bank_wind_drive without replan_gain" "damp_bank_wind_drive: needs replan_gain > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_ratio=0.16 --set tune.damp_bank_wind_drive=0.95 --set tune.replan_gain=0
check "--set bad tune.damp_bank_low_ratio" "damp_bank_low_ratio: must be 0 (off) or in (0.1, 1), got 1" "$rtg" fuzzy "$good" --set tune.damp_bank_low_ratio=1
check "damp_bank_low_ratio without replan_damping" "damp_bank_low_ratio: needs replan_damping > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_low_ratio=0.6 --set tune.replan_damping=0
check "--set bad tune.replan_hoist_fit" "replan_hoist_fit: must be 0 (off) or in (0, 1), got 1" "$rtg" fuzzy "$good" --set tune.replan_hoist_fit=1
check "replan_hoist_fit without replan_gain" "replan_hoist_fit: needs replan_gain > 0" "$rtg" fuzzy "$good" --set tune.replan_hoist_fit=0.05 --set tune.replan_gain=0 --set tune.damp_bank_wind_drive=0
check "--set bad tune.replan_brake" "replan_brake: must be 0 (never) or in (0, 100] m/s, got -1" "$rtg" fuzzy "$good" --set tune.replan_brake=-1
check "replan_brake without replan_gain" "replan_brake: needs replan_gain > 0" "$rtg" fuzzy "$good" --set tune.replan_brake=0.01 --set tune.replan_gain=0 --set tune.damp_bank_wind_drive=0 --set tune.replan_hoist_fit=0 --set tune.replan_hoist_lag=0
check "replan_brake with replan_deficit" "replan_brake: not with replan_deficit > 0" "$rtg" fuzzy "$good" --set tune.replan_deficit=0.03
check "--set bad tune.touchdown_lead_damped" "touchdown_lead_damped: must be 0 (off) or in (0, 0.15] m, got 0.5" "$rtg" fuzzy "$good" --set tune.touchdown_lead_damped=0.5
check "touchdown_lead_damped without replan_cable" "touchdown_lead_damped: needs replan_cable > 0" "$rtg" fuzzy "$good" --set tune.touchdown_lead_damped=0.05 --set tune.replan_cable=0
check "--set bad tune.damp_bank_start" "damp_bank_start: must be 0 (off) or 1 (on), got 0.5" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.damp_bank_start=0.5
check "--set bad tune.replan_damping_nominal" "replan_damping_nominal: must be 0 (off) or 1 (on), got 0.5" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_damping_nominal=0.5
check "replan_damping_nominal without replan_end_late" "replan_damping_nominal: needs replan_end_late > 0" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_damping_nominal=1 --set tune.replan_end_late=0
check "--set bad tune.damp_bank_high_ratio" "damp_bank_high_ratio: must be 0 (off) or in (0.1, 1), got 1" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.damp_bank_high_ratio=1
check "damp_bank_high_ratio without replan_damping" "damp_bank_high_ratio: needs replan_damping > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_high_ratio=0.4 --set tune.replan_damping=0 --set tune.damp_bank_low_ratio=0
check "--set bad tune.replan_damping_margin_gantry" "replan_damping_margin_gantry: must be 0 (off) or in (0, 1), got 1" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_damping_margin_gantry=1
check "replan_damping_margin_gantry without replan_damping" "replan_damping_margin_gantry: needs replan_damping > 0" "$rtg" fuzzy "$good" --set tune.replan_damping_margin_gantry=0.9 --set tune.replan_damping=0 --set tune.damp_bank_low_ratio=0
check "--set bad tune.cable_bank_ratio" "cable_bank_ratio: must be 0 (off) or in (0.2, 1), got 0.2" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.cable_bank_ratio=0.2
check "cable_bank_ratio without replan_cable" "cable_bank_ratio: needs replan_cable > 0" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.cable_bank_ratio=0.3 --set tune.replan_cable=0
check "damp_bank_start without replan_damping" "damp_bank_start: needs replan_damping > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_start=1 --set tune.replan_damping=0 --set tune.damp_bank_low_ratio=0
check "--set bad tune.obs_slow_bandwidth" "obs_slow_bandwidth: must be 0 (off) or in (obs_disturbance, obs_bandwidth) = (0.5, 3) rad/s, got 3" "$rtg" fuzzy "$good" --set tune.obs_slow_bandwidth=3
check "--set bad tune.obs_slow_noise" "obs_slow_noise: must be in [0, 0.1] m, got -0.001" "$rtg" fuzzy "$good" --set tune.obs_slow_noise=-0.001
check "--set bad tune.obs_slow_early" "obs_slow_early: must be 0 (off) or in [obs_slow_noise, 0.1] = [0.005, 0.1] m, got 0.004" "$rtg" fuzzy "$good" --set tune.obs_slow_early=0.004
check "--set bad tune.damp_bank_wind_low" "damp_bank_wind_low: must be 0 (off) or in (0.1, 1), got 1" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_low=1
check "damp_bank_wind_low without its bank" "damp_bank_wind_low: needs damp_bank_wind > 0 and replan_damping > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_wind_low=0.15 --set tune.damp_bank_calm=0 --set tune.damp_bank_wind=0 --set tune.damp_bank_wind_ratio=0 --set tune.damp_bank_wind_edge=0 --set tune.damp_bank_wind_drive=0
check "--set bad tune.damp_bank_calm" "damp_bank_calm: must be 0 (off) or in (0.1, 1), got 0.05" "$rtg" fuzzy "$good" --set tune.damp_bank_calm=0.05
check "damp_bank_calm without its banks" "damp_bank_calm: needs damp_bank_wind > 0 and replan_damping > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_calm=0.2 --set tune.damp_bank_wind=0 --set tune.damp_bank_wind_ratio=0 --set tune.damp_bank_wind_edge=0 --set tune.damp_bank_wind_drive=0
check "damp_bank_wind_ratio without its bank" "damp_bank_wind_ratio: needs damp_bank_wind > 0" "$rtg" fuzzy "$good" --set tune.damp_bank_wind=0 --set tune.damp_bank_wind_ratio=0.16
check "3D controller with the deficit re-plan (2D only)" "camera_delay_max or replan_deficit (give 0)" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini" --fis "$dir/../../../cases/tuned.fll" --set tune.replan_deficit=0.03
check "--set bad tune.camera_stamp" "--set tune.camera_stamp: must be 0 or 1, got 0.5" "$rtg" fuzzy "$good" --set tune.camera_stamp=0.5
check "--set bad plant.sense_stamp" "--set plant.sense_stamp: must be 0 or 1, got 0.5" "$rtg" fuzzy "$good" --set plant.sense_stamp=0.5
check "--set bad plant.sense_stamp_error" "--set plant.sense_stamp_error: must be in [-1, 1] s, got 2" "$rtg" fuzzy "$good" --set plant.sense_stamp_error=2
check "--set bad tune.replan_margin" "replan_margin: must be in [0.5, 1], got 1.2" "$rtg" fuzzy "$good" --set tune.replan_margin=1.2
check "--set bad tune.starts" "starts: must be 1..16, got 17" "$rtg" tune "$dir/../../../cases/tune_fast.ini" --set tune.starts=17
check "thesis controller on a 3D move" "the thesis controller flies trolley and hoist only" "$rtg" fuzzy "$dir/../../../cases/plan_3d.ini"
check "--set negative h_min" "--set sim.h_min: must not be negative" "$rtg" simulate "$good" --set sim.h_min=-1e-3
check "--set too many output rows" "--set sim.dt_out: 1e+26 output rows (t_end / dt_out + 1), up to 2.56e+28 bytes" \
    "$rtg" simulate "$good" --set sim.t_end=1e20 --set sim.dt_out=1e-6
check "--set too many RK4 steps" "--set sim.t_end: t_end / dt_rk4 = 1e+22 RK4 steps is more than 10^12" \
    "$rtg" simulate "$good" --set sim.method=rk4 --set sim.t_end=1e20 --set sim.dt_out=1e20
check "--set inf" "expected a finite number, got 'inf'" "$rtg" simulate "$good" --set limits.hoist_vel=inf
check "--set zero limit" "--set limits.trolley_vel: must be positive" "$rtg" simulate "$good" --set limits.trolley_vel=0
check "missing case" "cannot open" "$rtg" simulate "$dir/does_not_exist.ini"
# issue 15: keys of sections the command does not read, sizes, messages
check "--set key of a section simulate does not read" "--set plan.typo: unknown key (known: segments" \
    "$rtg" simulate "$good" --set plan.typo=3
check "--set too large an output" "--set sim.dt_out: 1000000001 output rows" "$rtg" simulate "$good" --set sim.dt_out=5e-8
check "--set dt_out blamed, not t_end" "--set sim.dt_out:" "$rtg" simulate "$dir/../../../cases/exp6_all_motions.ini" --set sim.dt_out=1e-12
check "--set max_output_bytes" "--set sim.max_output_bytes: must be at least 1" "$rtg" simulate "$good" --set sim.max_output_bytes=0
check "--set cable length printed exactly" "--set initial.l: cable length 3.9999999999 m outside" \
    "$rtg" simulate "$good" --set initial.l=3.9999999999
check "--set cable_start blamed, not [initial] l" "--set move.cable_start: cable length 3.9 m outside" \
    "$rtg" simulate "$good" --set move.cable_start=3.9
check "--set overflow" "expected a finite number, got '1e400'" "$rtg" simulate "$good" --set crane.damping_r=1e400
check "--set control bytes escaped" "--set crane.mass: expected a finite number, got '1\x1b[31m'" \
    "$rtg" simulate "$good" --set "crane.mass=1$(printf '\033')[31m"
# an underflowing value is a number (the nearest double), not an error
if "$rtg" simulate "$good" --set crane.damping_r=1e-310 --set sim.t_end=1 >/dev/null 2>"$tmp/err"; then
    echo "ok   --set damping_r = 1e-310 accepted"; pass=$((pass + 1))
else
    echo "FAIL --set damping_r = 1e-310: $(cat "$tmp/err")"; fail=$((fail + 1))
fi
# a UTF-8 byte-order mark (spreadsheet exports) is skipped: case, motion CSV
printf '\357\273\277[sim]\nt_end = 1\n[inputs]\nfile = bom_motion.csv\n' > "$tmp/bom.ini"
printf '\357\273\277t,x_T\r\n' > "$tmp/bom_motion.csv"
for i in 0 1 2 3 4 5 6 7 8 9; do printf '0.%s,0\r\n' "$i" >> "$tmp/bom_motion.csv"; done
if "$rtg" simulate "$tmp/bom.ini" >/dev/null 2>"$tmp/err"; then
    echo "ok   byte-order marks and CRLF in case and motion CSV accepted"; pass=$((pass + 1))
else
    echo "FAIL byte-order mark: $(cat "$tmp/err")"; fail=$((fail + 1))
fi
printf 't,x_T\n0,0\n0.1,0\000\n' > "$tmp/nul_motion.csv"
printf '[inputs]\nfile = nul_motion.csv\n' > "$tmp/nul_motion.ini"
check "NUL byte in a motion CSV" "nul_motion.csv:3: NUL byte in the line" "$rtg" simulate "$tmp/nul_motion.ini"
# 100,000 keys: an error at the first unknown one, at once (ctest TIMEOUT)
awk 'BEGIN { print "[crane]"; for (i = 0; i < 100000; i++) print "k" i " = " i }' > "$tmp/many.ini"
check "100,000 keys" "many.ini:2: [crane] k0: unknown key" "$rtg" simulate "$tmp/many.ini"
# --set over a key the file already gives, in a section another module reads
printf '[fuzzy]\ncontrol_period = 0.01\n' > "$tmp/override.ini"
cat "$good" >> "$tmp/override.ini"
"$rtg" fuzzy "$tmp/override.ini" --set fuzzy.control_period=0.02 --json "$tmp/o.json" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ]; then
    echo "FAIL --set over a file key of [fuzzy]: $(cat "$tmp/err")"; fail=$((fail + 1))
else
    echo "ok   --set over a file key of [fuzzy]: accepted (exit $rc)"; pass=$((pass + 1))
fi
# the batch moves CSV: each bad cell named by file:line and column
moves() { # name expected_text row
    printf 'name,d0,target,cable_start,cable_end\n%s\n' "$3" > "$tmp/moves_$1.csv"
    check "batch $1" "$tmp/moves_$1.csv:2: $2" "$rtg" batch "$tmp/moves_$1.csv" "$good"
}
moves nan "d0: expected a number, got 'nan'" "a,nan,0,4,10"
moves inf "target: expected a number, got 'inf'" "a,3,inf,4,10"
moves zero_cable "cable_start: a cable length must be positive, got 0 m" "a,3,0,0,10"
moves negative_cable "cable_end: a cable length must be positive, got -10 m" "a,3,0,4,-10"
moves empty_name "empty name" ",3,0,4,10"
moves decimal_comma "6 fields where the header has 5 (a decimal comma?" "a,1,5,0,4,10"
moves extra_field "6 fields where the header has 5" "a,3,0,4,10,7"
moves missing_field "4 fields where the header has 5" "a,3,0,4"
moves quoted_number "d0: expected a number, got '1,5' (a decimal comma? numbers take a point)" 'a,"1,5",0,4,10'
moves stray_quote "field 1: a quote inside an unquoted field" 'a"b,3,0,4,10'
moves open_quote "field 1: a quoted field is not closed" '"a,3,0,4,10'
moves after_quote "field 1: text after the closing quote" '"a"b,3,0,4,10'
printf '\357\273\277name,d0\n"x, \"\"y\"\"",nan\n' > "$tmp/moves_bom.csv"
check "batch moves: BOM skipped, quoted name with comma and quotes" "$tmp/moves_bom.csv:2: d0: expected a number, got 'nan'" \
    "$rtg" batch "$tmp/moves_bom.csv" "$good"
echo "bad_inputs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
