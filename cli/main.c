/* rtg: the command-line front end. It parses arguments and calls the
 * modules; every command turns results into exit statuses in one place
 * (0 done, 1 goal not reached, 2 bad input), see ../shared/interfaces.md. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "crane.h"
#include "rtg_cli.h"

#ifndef RTG_VERSION
#define RTG_VERSION "0.1.0"
#endif

/* The message with control bytes (a value's ESC, CR, NUL...) shown as \xNN,
 * so that what a file or argument holds cannot drive the terminal; line
 * breaks of multi-line messages stay. */
int rtg_fail(int code, const char *fmt, ...)
{
    char msg[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fputs("rtg: ", stderr);
    for (const unsigned char *p = (const unsigned char *)msg; *p; p++)
        if ((*p < 0x20 && *p != '\n') || *p == 0x7f)
            fprintf(stderr, "\\x%02x", *p);
        else
            fputc(*p, stderr);
    fputc('\n', stderr);
    return code;
}

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *usage;
    const char *help;
} command;

static const command commands[] = {
    {"simulate", cmd_simulate, "rtg simulate CASE [--set KEY=VALUE]... [--out traj.csv]",
     "Integrate the crane model over the case's input profile and write the trajectory CSV\n"
     "(t,x_v,y_v,theta_v,x_T,l,r_x,r_y,theta_s,x_s,y_s,z_s,v_x_T,a_x_T,v_l,a_l; SI, radians).\n"
     "Without --out the CSV goes to standard output. With [crane] model = cables: the four-cable\n"
     "multibody reference model (6-DOF spreader on elastic cables), with T1..T4 (N) appended.\n"
     "[sim] keys: t_end, dt_out, rtol, atol, method (cvodes | erk | rk4; erk: explicit Verner 6(5)\n"
     "pair with error control at rtol/atol, steps ending on every output, 4-8x faster than cvodes\n"
     "on experiment 6), dt_rk4 (0.01 s), max_steps\n"
     "(integrator steps between two outputs, 200000), h_min (smallest CVODES step, s; 0: none; both\n"
     "for the single-body models only), max_output_bytes (the largest trajectory CSV the case may\n"
     "ask for, 4e9: (t_end / dt_out + 1) rows of up to 16 bytes a column are estimated before the run).\n"
     "Outputs: '-' is standard output; a device or FIFO is written in place; a symbolic link is\n"
     "followed; an output that is also an input is refused.\n"
     "Exit 1 if the integrator fails (the message says when in the run and what to try)."},
    {"plan", cmd_plan, "rtg plan CASE [--set ...] [--out plan.csv] [--json summary.json] [--case-out replay.ini]",
     "Time-optimal trolley and hoist profile for the case's [move] (Ipopt over the CVODES shooting\n"
     "model): start at rest at cable_start with the trolley at target + d0, land at cable_end over the\n"
     "target at rest, sway below sway_tolerance. Writes the trajectory CSV (stdout without --out; the\n"
     "simulate columns, then v_x_v,a_x_v,v_y_v,a_y_v,v_theta_v,a_theta_v: the gantry's rates and\n"
     "accelerations), the JSON summary (status, T, T_rigid, residual_sway_m, misalignment_m, iterations, solve_s)\n"
     "and a replay case. [plan] keys: segments (40), samples, tol, constr_tol, max_iter, rtol, atol,\n"
     "check_rtol, check_atol, jerk_trolley, jerk_hoist, jerk_gantry (m/s^3, gantry X and Y),\n"
     "jerk_yaw_deg (deg/s^3; each 0: no limit), smooth, smooth_3d (0: a 3D move's without\n"
     "stacks), stacks (\"x_from x_to height; ...\", or \"x_from x_to y_from y_to height; ...\": a stack\n"
     "bounded in Y too, counted only where the footprint overlaps it in X and Y), stack_file (CSV\n"
     "x_from,x_to,height or x_from,x_to,y_from,y_to,height; a relative name is relative to the case\n"
     "file), block_file (a block as a grid: a line per bay along Y, a comma-separated tier count per\n"
     "row along X, '#' comments; relative to the case file) with block_origin_x, block_origin_y (the\n"
     "centre of the first cell, m; 0), block_row_pitch (rows' centre distance along X, m; needed),\n"
     "block_bay_pitch (bays' along Y, m; needed), block_container_width (along X, 2.438 m),\n"
     "block_container_length (along Y, 6.058 m), block_tier_height (2.591 m): each loaded cell is a\n"
     "container stack, equal neighbours merged into one stack where exact (they touch, or the load's\n"
     "footprint cannot fit in the gap); a bad cell is an error naming file:line:column,\n"
     "stack_margin, stack_strategy (skyline: start from a rigid hoist-up, cross,\n"
     "lower profile that clears the stacks; plain: the plain move's guess, the method before),\n"
     "stack_mu_max (planar moves over stacks: the cap of Ipopt's adaptive barrier parameter, 1e-2;\n"
     "0: Ipopt's own, the method before), stack_mu_max_3d (the same cap on 3D moves over stacks;\n"
     "0, Ipopt's own, the default), stack_hessian (planar moves over stacks with the rk4\n"
     "integrator: sr1, the limited-memory SR1 update (default); exact, the Lagrangian's Hessian by\n"
     "differences of each segment's adjoint gradient: fewer iterations, other local optima),\n"
     "stack_aggregate (1/m; 0: a clearance row per sample, default; rho > 0: one per segment and\n"
     "stack, the samples' smooth minimum), stack_smin (1/m, planar moves over two or more stacks;\n"
     "0: a clearance row per sample and stack, default; rho > 0: one per sample, the stacks'\n"
     "smooth minimum: a smaller KKT system, other local optima), stack_plain_first (planar moves\n"
     "over stacks from rest:\n"
     "1, default: first the move planned without its stacks, taken when its re-flight passes the\n"
     "verification over the stacks; 0: the stack NLP only, the method before),\n"
     "spreader_half_width,\n"
     "container_height, container_width,\n"
     "container_length (a laden move: the container's underside and footprint clear the stacks,\n"
     "checked against stack_margin on the dense re-flight), full_state, print_level (Ipopt's log, on\n"
     "standard output: only with --out FILE), ipopt (\"name=value, ...\": Ipopt options, each checked\n"
     "against Ipopt's own list for its type and range; output_file and other file options refused).\n"
     "3D moves: [move] gantry_d0 (gantry X travel, m: it starts at [initial] x_v and ends at x_v -\n"
     "gantry_d0), target_y (the container's global Y, m; default: the gantry keeps its Y),\n"
     "theta_v_end_deg (gantry yaw at the end; the start is [initial] theta_v_deg; within +-45 deg),\n"
     "skew_tolerance_deg (0.1). A gantry axis whose end differs from its start is driven (its\n"
     "[limits] gantry_acc, gantry_vel, yaw_acc_deg, yaw_vel_deg), a still one stays still; the\n"
     "trolley then moves only if its own end differs; the end adds the spreader's Y over target_y,\n"
     "r_y and theta_s at rest and the residual skew below skew_tolerance_deg (JSON\n"
     "residual_skew_deg, 3D moves only).\n"
     "A start skew ([initial] theta_s_deg, v_theta_s_deg) that no driven axis steers (no gantry yaw):\n"
     "the move ends at T as it may, then the plan holds at the end, drives at rest, for the damping\n"
     "until the skew is within skew_tolerance_deg (the hold re-flown), and says so: a note on stderr;\n"
     "JSON skew_at_T_deg, skew_wait_s (the verified hold), skew_wait_estimate_s (2 ln(A_T / tol) / c,\n"
     "c the yaw's damping), T_ready = T + skew_wait_s, note; residual_skew_deg is then after the hold.\n"
     "Exit 1: infeasible move, solver failure or failed re-simulation check (never reported optimal)."},
    {"batch", cmd_batch, "rtg batch MOVES.csv [CASE] [-j N] [--cold] [--out summary.csv]",
     "Plan many moves in parallel (-j, all cores by default). MOVES.csv has a header with the columns\n"
     "name, d0 or start, target, cable_start, cable_end, gantry_d0, target_y, theta_v_end_deg (3D\n"
     "moves, as the [move] keys), stacks (any but name optional; CASE gives the\n"
     "crane and the defaults). One summary row per move (status, T, T_rigid, residual_sway_m,\n"
     "misalignment_m, residual_skew_deg, iterations, solve_s, message); a failed move is its row, the batch goes on; exit 1\n"
     "if any move failed. Built with cmake -DRTG_MPI=ON: mpirun -n N rtg batch ... plans on ranks 1..N-1\n"
     "(rank 0 hands the moves out and writes the summary; -j is not used). --cold: every move from its\n"
     "own cold start, no warm starts from neighbouring moves (the reference the warm starts are checked\n"
     "against)."},
    {"fuzzy", cmd_fuzzy, "rtg fuzzy CASE [--fis controller.fll] [--set ...] [--out traj.csv] [--json summary.json]",
     "Fly the case's [move] (chapter-7 task) with a fuzzy controller in closed loop, on the crane the\n"
     "case's [plant] describes (absent: the model itself): the thesis controller (cases/thesis.fll, built\n"
     "in) by default, or any compatible FLL; a tracking controller (rtg tune's output) flies the planned\n"
     "move (made at [tune] plan_margin of the trolley limits, 1: the time optimum) and reports\n"
     "max_track_dev_m, T_plan, T_opt.\n"
     "JSON: landed, T_land, eps_m (x_c - x_s at touch-down), v_land_m_s, u_land_m_s, plant.\n"
     "[fuzzy] keys: control_period (0.01 s), t_max (120 s), tgo_switch (20/3 s), dt_out (0.05 s),\n"
     "integrator (rk4 | cvodes); the touch-down period is redone by CVODES at [sim] rtol, atol.\n"
     "[plant] keys (the plan and the controller's model stay nominal; defaults in brackets):\n"
     "  name (nominal; custom when any key is given)\n"
     "  damping_r_scale damping_alpha_scale damping_theta_scale (1; 0..100): the plant's swing and skew damping\n"
     "  r_x r_y (0 m) v_r_x v_r_y (0 m/s): initial swing added to the start\n"
     "  trolley_gain hoist_gain gantry_gain (1; 0.01..10): actual / commanded acceleration\n"
     "  trolley_lag hoist_lag gantry_lag (0 s; 0..10): first-order drive lags\n"
     "  noise_sd (0 m), sense_delay (0 s), sense_rate (0 Hz: every period), seed (0): the camera that\n"
     "    senses the spreader's x_s (Gaussian noise per sample, delay, sample and hold)\n"
     "  sense_stamp (1; 0: none) and sense_stamp_error (0 s; -1..1): the camera stamps each frame with\n"
     "    the time its image was taken (plus the error: a clock off the controller's)\n"
     "  cable_offset (0 m): measured minus true cable length (the height the controller sees shifts too)\n"
     "  wind_force wind_force_y (0 N): steady horizontal force on the spreader; wind_gust (0 N) and\n"
     "    wind_gust_period (8 s): F (1 + gust/|F| (1 - cos(2 pi t / period)) / 2), along X when F = 0\n"
     "  payload_mass (0 kg): a container on the spreader (m_s and I_s grow in proportion)\n"
     "Plant files (cases/plants/*.ini, one [plant] section each) and lists of them (*.list) are what\n"
     "rtg tune trains on ([tune] plants, robust_plants) and what rtg bench --plants flies.\n"
     "Exit 1 if it does not land within move.landing_tolerance."},
    {"tune", cmd_tune, "rtg tune CASE [--d0 LIST] [--out tuned.fll] [--json report.json] [--seed N] [-j N] [--starts-out PREFIX]",
     "Tune a fuzzy tracking controller against time-optimal plans (references planned at [tune] plan_margin\n"
     "of the trolley limits, 1); exit 1 when the tuned controller misses a validation or robustness\n"
     "requirement (the controller and report are still written).\n"
     "[tune] starts = K runs K tunings from seeds derived from --seed and keeps the best training result;\n"
     "with [tune] select_plants (a plant file or list; tune_ch7.ini: plants/select_mix.list) the start\n"
     "that meets the training constraint and misses fewest flights on those held-out plants (training and\n"
     "validation moves); --starts-out PREFIX writes every start's controller as PREFIX0.fll, PREFIX1.fll, ...\n"
     "The loop's observer and estimators ([tune] keys, defaults in brackets): obs_bandwidth (3 rad/s,\n"
     "swing), obs_disturbance (0.5 rad/s: a steady force such as wind, estimated; the trolley reference\n"
     "is offset so that the spreader lands on the target; 0: none), obs_slow_bandwidth (2D, 0 = off; 1.5 rad/s\n"
     "in ch7.ini: once the camera is found slow, 0.05 s or more between samples, and noisy, obs_slow_noise\n"
     "(0.005 m) or more from its first 20 second differences of the measured swing error, the loop's swing\n"
     "and wind-offset inputs come from a second observer with its double pole here), gain_time (2 s: the drives' gains\n"
     "estimated from the encoders and divided out; 0: none), damp_adapt (0 1/s: an adapted swing\n"
     "damping, cancelled through the trolley by the fraction damp_cancel, 1), camera_stamp (0; 1 in ch7.ini and\n"
     "plan_3d.ini: each camera sample taken at its age from its frame's time stamp, where the camera stamps\n"
     "its frames; then camera_delay and the search are not used), camera_delay (0 s: the camera's delay,\n"
     "known), camera_delay_max (0 s; 0.1 in ch7.ini: the camera's delay searched in [0, this];\n"
     "camera_delay_ratio 0.1), touchdown_speed (0.16 m/s; 0: off) and touchdown_margin (0.05 m): the\n"
     "hoist's lowering speed capped at sqrt(speed^2 + 2 a_max (h - margin)), h the cable still to\n"
     "lower; replan (0 s: re-plan the rest of the move from the observed state every replan s, none\n"
     "within replan_stop, 2 s, of its end); replan_deficit (0 m/s: re-plan the rest of the move when the\n"
     "trolley's saturation has cost this much speed since the last re-plan, at replan_margin, 0.95, of\n"
     "its acceleration limit, at least replan_gap, 3 s, apart; none within replan_stop of the end);\n"
     "replan_wind (0 m/s^2; 0.02 in plan_3d.ini, 0.05 in ch7.ini: re-plan the rest of the move when the\n"
     "observed steady disturbance, a wind, differs from the planned one by this much, at least replan_gap\n"
     "apart; in 2D once, at 0.97 of the trolley's speed limit, when the wind holds the spreader back while\n"
     "the plan cruises at that limit);\n"
     "replan_damping (0; 0.1 in plan_3d.ini and ch7.ini: re-plan the rest of the move with the radial swing damping D_r estimated in\n"
     "flight when it differs from the planned one by more than this fraction, at least replan_gap apart);\n"
     "replan_damping_grid (2D, 0 m; > 0: the first such re-plan from the reference's own state plus the\n"
     "measured deviations rounded to this grid: kept in the reference, the tuner's evaluations solve it once);\n"
     "replan_gain (0; 0.06 in ch7.ini, tune_ch7.ini and plan_3d.ini: re-plan the rest of the move at the drives'\n"
     "gains estimated in flight when the trolley's (3D: or the gantry's) has settled more than this from the\n"
     "gain planned with and the plan asks more of it than it gives; at replan_gain_margin, 1, of the trolley's limit times its gain).\n"
     "damp_bank_disturbance (2D, 0 = the observer's obs_disturbance, the default: the disturbance pole of the\n"
     "damping bank's candidates, rad/s; faster, a wind's onset is taken up as wind, not as damping; 1.5 in ch7.ini;\n"
     "3D: only damp_bank_wind's second bank's pole);\n"
     "damp_bank_wind (2D and 3D, 0 m/s^2: the 2D bank at damp_bank_disturbance from the start; > 0, 0.05 in\n"
     "ch7.ini, off in plan_3d.ini: the bank at the observer's pole and a second one at damp_bank_disturbance, whose\n"
     "estimate the damping re-plan takes once the steady wind estimated exceeds this: a windless flight the same\n"
     "bits as without it);\n"
     "replan_damping_late (2D, 0: a damping re-plan whose reference ends more than this fraction of the\n"
     "first reference's T after the reference flown is refused, the reference flown kept; 0: none refused;\n"
     "0.1 in ch7.ini);\n"
     "damp_bank_wind_ratio (2D and 3D, 0 = off; off in plan_3d.ini; 0.16 in ch7.ini: damp_bank_wind's bank settles also where its best\n"
     "candidate leaves less than this fraction (0.1 otherwise) of the observer's squared innovations, its estimate\n"
     "then at least x1.8 the damping planned: a gust's swell is not a damping candidate's to explain);\n"
     "damp_bank_wind_edge (2D and 3D, 0 = off; 1 in ch7.ini, with damp_bank_wind_ratio: that settling also takes\n"
     "the range's upper end, x4, as the estimate);\n"
     "damp_bank_wind_drive (2D and 3D, 0 = off; 0.95 in ch7.ini: damp_bank_wind_ratio's and _edge's settling only while\n"
     "the drives' estimated gains (2D both; 3D the trolley's, hoist's, gantry's) are at least this: a drive's\n"
     "mismatch is not read as damping);\n"
     "damp_bank_low_ratio (2D and 3D, 0 = off; 0.6 in ch7.ini and plan_3d.ini: where the first damping bank's own\n"
     "test has no estimate, it settles also at this ratio, for an estimate at most x0.75 of the damping planned whose\n"
     "best candidate's residue is at least 0.5 mm: camera noise, not a drive lag's misfit);\n"
     "damp_bank_wind_low (2D and 3D, 0 = off; 0.15 in ch7.ini; needs damp_bank_wind: the wind seen, its bank settles also where its best\n"
     "candidate leaves less than this fraction of the observer's squared innovations, for an estimate at most x0.75\n"
     "of the damping planned);\n"
     "damp_bank_calm (2D, 0 = off; 0.2 in ch7.ini; needs damp_bank_wind: no wind seen and the first damping bank unsettled, the\n"
     "second bank's settled estimate, within x1.41 of the damping planned, is taken for the damping re-plan where the\n"
     "first bank's best candidate, within one of the second's, leaves less than this fraction of the observer's\n"
     "squared innovations: a damping between two candidates);\n"
     "damp_bank_rate (2D, 0; 1: the damping bank's candidates estimate the disturbance's rate too, a ramp).\n"
     "replan_damping_iso (3D, 0 = off; 0.5 in plan_3d.ini; needs replan_damping: after a damping re-plan, the\n"
     "swing's tangential damping D_alpha and the skew's D_theta tested for the same scale as D_r (a second damping\n"
     "bank with D_alpha scaled, a second skew observer with D_theta scaled); one that leaves less than this fraction\n"
     "of its counterpart's squared innovations re-plans the rest with that damping scaled too).\n"
     "replan_end_late (3D, 0: a wind's or damping's re-plan whose reference ends more than this fraction of the\n"
     "first reference's T after the first reference's end is refused, the reference flown kept (a wind's at drives'\n"
     "gains below 1 first tried again at the nominal gains); 0: none refused; 0.02 in plan_3d.ini).\n"
     "replan_cable (2D and 3D, 0 m; 0.04 in ch7.ini, tune_ch7.ini and plan_3d.ini: the cable sensor's offset\n"
     "estimated in flight from the swing's frequency (3D: along X and Y), a bank of observers over\n"
     "-0.15..0.15 m; settled more than this from the offset corrected so far, the loop's cable is\n"
     "corrected by it and the rest of the move re-planned).\n"
     "wind_offset_lead (3D, 0 s = off; 0.4 in plan_3d.ini: in a swing channel whose reference was planned with a\n"
     "wind of at least replan_wind along it, the wind offset (the trolley's or the gantry's reference shifted by\n"
     "b^ l / g) from the observer's b^ led by this time, against its disturbance lag on a gust).\n"
     "touchdown_lead_calm (3D, 0 = off, the default; 1: touchdown_lead only where the reference flown was not\n"
     "planned with a wind of at least replan_wind along either swing channel).\n"
     "damp_bank_start (3D, 0 = off, the default; 1 in plan_3d.ini: the damping banks' candidates start from\n"
     "the first measured swing errors, as the observers and the 2D controller's banks do; needs replan_damping).\n"
     "damp_bank_high_ratio (3D, 0 = off, the default; 0.4 in plan_3d.ini: the first damping bank settles also\n"
     "where its best candidate leaves less than this of the observer's squared innovations, if its estimate\n"
     "is x1.8 the damping planned or more; needs replan_damping).\n"
     "replan_damping_nominal (3D, 0 = off, the default; 1 in plan_3d.ini: a damping re-plan refused by\n"
     "replan_end_late at the drives' estimated gains is tried again at their nominal gains, as a wind's is;\n"
     "needs replan_end_late).\n"
     "replan_damping_margin_gantry (3D, 0 = off, the default: a damping re-plan plans the gantry's X and Y\n"
     "accelerations at this fraction (0..1) of their true limits times their gains below 1, the yaw, trolley\n"
     "and hoist at theirs, where the damping estimated is below the model's; needs replan_damping).\n"
     "cable_bank_ratio (3D, 0 = off, the default: the cable bank's estimate taken where its best candidate\n"
     "leaves less than this (0.2..1) of the squared innovations at the offset corrected so far, not 0.2;\n"
     "needs replan_cable).\n"
     "replan_wind_eq_min (3D, 0 m/s^2 = off, the default, or in (0, 1]: a failed re-plan under an observed\n"
     "steady wind of at least this is tried again about the wind's equilibrium, with the force the reference\n"
     "flown was planned with, then without a force; not set in plan_3d.ini).\n"
     "drive_lag_max (2D, 0 s = off, measured and left off: the drives' first-order lags estimated in flight\n"
     "over [0, this], the trolley's lag led in the feed-forward, each lag's fit giving its drive's gain).\n"
     "replan_behind (2D, 0 m = off; 0.1 in ch7.ini: the trolley cruising at its speed limit behind the\n"
     "cruising reference by more than this, a drive lag's tau v_max, re-plans the rest of the move once at\n"
     "replan_behind_margin (0.85) of its acceleration limit times its lag-fitted gain and leads its lag from\n"
     "then on; a flight that never falls behind the same bits as without it).\n"
     "replan_behind_damping (2D, 0 = off; 0.5 in ch7.ini: that re-plan at the damping bank's best\n"
     "candidate's D_r where it leaves less than this ratio of the observer's squared innovations, though\n"
     "not settled yet; with replan_damping).\n"
     "replan_behind_keep (2D, 0 = off; 1 in ch7.ini: once that re-plan is made, every later re-plan of the\n"
     "flight (not the wind's) at most at replan_behind_margin of the trolley's acceleration limit).\n"
     "replan_behind_lag (2D, 0 s = off; 0.2 in ch7.ini: where that re-plan's lag bank has found a trolley\n"
     "lag of at least this, a re-plan before it (not the wind's) is made as it is: the lag-fitted gain, its\n"
     "margin, the lag led from then on).\n"
     "replan_damping_lag (2D, 0 s = off; 0.1 in ch7.ini: where that lag bank has found a trolley lag of at least\n"
     "this, not led yet, the damping re-plan is refused: a lag's swing read as damping), replan_damping_lag_ratio\n"
     "(0 = always refused; 0.02 in ch7.ini: made still where its candidate leaves less than this of the\n"
     "observer's squared innovations).\n"
     "touchdown_lead (2D and 3D, 0 s = off, the default; 0.5 in ch7.ini and plan_3d.ini): the hoist's reference creeps from this\n"
     "long before the reference's end, from the planned state there, instead of from rest at the end: a\n"
     "spreader the cable reads too high is met at speed; the planned landing (2 - sqrt 2) of it early at\n"
     "sqrt 2 times the hoist's limit times it. touchdown_lead_late (0 = always, the default; 0.02 in ch7.ini):\n"
     "the lead only where a re-plan has made the reference flown end more than this ratio of T late.\n"
     "touchdown_lead_damped (2D, 0 m = off, the default; 0.05 in ch7.ini; needs replan_cable): the lead also\n"
     "where the reference flown was planned at a damping other than the model's (a damping re-plan, wherever\n"
     "it ends) and the cable bank's best candidate, settled or not, reads the cable at least this long.\n"
     "replan_arrive (2D and 3D, 0 m/s = off, the default; 0.12 in ch7.ini, off in plan_3d.ini): after a\n"
     "damping re-plan, the hoist's reference over the re-plan's last 3 s reaches the landing at this speed\n"
     "instead of at rest (where the plan's hoist has the slack): a spreader the cable reads d low touches down\n"
     "d / v early, not sqrt(2 d / a).\n"
     "replan_hoist_fit (2D, 0 = off, the default; 0.05 in ch7.ini; needs replan_gain): a re-plan takes the\n"
     "hoist's gain estimate below 1 only where the gain watch's fit of the hoist's acceleration on its command\n"
     "leaves less than this of its square unexplained (a hoist lag read as a gain fits badly), else 1.\n"
     "replan_brake (2D, 0 m/s = off, the default; 0.01 in ch7.ini; needs replan_gain): replan_deficit's\n"
     "re-plan, its lost speed counted only while the reference brakes the trolley and the trolley's gain\n"
     "estimate has settled at least 0.01 below the gain planned (a trolley a few per cent weak).\n"
     "replan_wind_eq (2D, 0 = off; 2 in ch7.ini: 1 plans the re-plans about the observed wind's equilibrium\n"
     "(the planned force in the model, the start's trolley and swing shifted by the wind's offset) instead of\n"
     "with the wind in the model; 2 only as the retry of a re-plan that failed, refused where it ends more\n"
     "than 0.02 T after the reference flown).\n"
     "replan_wind_eq_late (2D, 0 = off, the default; 0.04 in ch7.ini; needs replan_wind_eq = 2 and\n"
     "replan_damping_late): a damping re-plan with the observed wind in the model that replan_damping_late\n"
     "refuses (it ends too late) is tried once more about the wind's equilibrium, taken where it ends at most\n"
     "this (of T) after the reference flown.\n"
     "replan_hoist_curve (2D, 0 = off, the default; 0.99 in ch7.ini): a re-plan that failed (with\n"
     "replan_wind_eq's retry) where the hoist's rate is past its braking curve sqrt(2 a d) to the end's cable\n"
     "(no plan stops it there) is tried once more from that rate cut to this times the curve.\n"
     "replan_damping_hoist (2D, 0 = off, the default; 0.75 in ch7.ini): a damping re-plan where the hoist's\n"
     "gain fit shows a lag (0.002 of its acceleration's square unexplained) is planned once more with the\n"
     "hoist's limit times this, taken where it ends at most 0.005 T after the plan at the full limit.\n"
     "replan_start_clamp (2D, 0 = off, the default and in ch7.ini; 1: a re-plan's start takes an encoder\n"
     "speed past the trolley's or hoist's speed limit at the limit: the planner refuses such a start).\n"
     "replan_hoist_lag (2D, 0 = off, the default; needs replan_hoist_fit; in [0.5, 1)): where replan_hoist_fit\n"
     "refuses the hoist's gain estimate (a lag), a re-plan takes the hoist's limit times this instead of 1.\n"
     "Multi-start: [tune] starts (1) runs the whole tuning (ISRES, then COBYLA, from the start\n"
     "controller) from that many NLopt seeds derived from --seed and keeps the controller with the best\n"
     "TRAINING objective (never chosen on validation or robustness flights); the same at any -j.\n"
     "3D (issue 17): a case with [tune] moves3d (a moves CSV of 3D moves, relative to the case) tunes\n"
     "the 3D controller's gantry and yaw engine instead (tuner/tune3d.c): --fis is the 2D controller\n"
     "(default cases/tuned_noreplan.fll), fixed on the trolley and hoist and the start of the gantry's\n"
     "breakpoints; LN_COBYLA over [tune] local_maxeval evaluations of the moves on the training plants\n"
     "([tune] plants, training_plants; objective weights w_eps, w_time and w_skew, 1); --out (default\n"
     "tuned3d.fll) the gantry/yaw engine, --json a report. Example: rtg tune cases/tune_3d.ini --fis\n"
     "cases/tuned_noreplan.fll --out cases/tuned3d.fll -j 2. Exit 1 when a training flight misses 25 mm/0.24 deg."},
    {"bench", cmd_bench, "rtg bench [CASE] [--d0 LIST] [--fis tuned.fll] [--plants FILE] [--out bench.csv] [--plot DIR] [-j N] [--no-tuned]",
     "Compare, for each D0, the rigid-body bound, the time-optimal plan, the thesis controller and the\n"
     "tuned controller (cases/tuned.fll unless --fis or --no-tuned) on the case's [plant]: aligned table,\n"
     "performance figures, the bench CSV (--out) and gnuplot PNGs (--plot DIR). --plants FILE (a plant\n"
     "file or a list, e.g. cases/plants/robust.list) adds, per D0, the worst |eps| and the worst\n"
     "T_land / T_opt of the thesis, the untuned and the tuned controller over those plants (columns\n"
     "worst_eps_*, worst_trel_*, misses_*; a plot). Default CASE cases/ch7.ini, D0 LIST 2,4,...,16 (also\n"
     "FROM:TO:STEP), -j N threads. Exit 1 if a plan fails, a controller misses the landing tolerance on\n"
     "the case's plant, or the plots cannot be drawn (gnuplot missing).\n"
     "rtg bench [CASE_3D] --moves3d MOVES.csv [--fis tuned.fll] [--fis-gantry tuned3d.fll] [--no-tuned]\n"
     "[--out bench3d.csv] [-j N]: the 3D table (issue 17):\n"
     "--moves3d MOVES.csv (the moves-file columns of rtg batch: d0, target_y,\n"
     "gantry_d0, theta_v_end_deg, cable_start, cable_end, ...; default CASE cases/plan_3d.ini), or a 3D\n"
     "CASE alone (default moves cases/moves3d.csv). Per move: the travel of each driven axis, T_rigid\n"
     "(the slowest axis alone, bang-coast-bang at its limits), T_opt (the 3D time-optimal plan, as rtg\n"
     "plan), T_seq (the axes one after another: the SUM of the axes' rigid bang-coast-bang times, swing\n"
     "ignored, a lower bound of any sequential move), saved = 100 (T_seq - T_opt) / T_seq %, the residual\n"
     "sway (both directions), skew and, where the plan waits for the damping of a skew nothing steers,\n"
     "the wait. --out writes the 3D CSV (its own columns: name,status,dx_v,dy_v,dtheta_v_deg,dx_T,dl,\n"
     "T_rigid,T_seq,T_opt,saved_pct,residual_sway_m,residual_skew_deg,misalignment_m,skew_wait_s,\n"
     "iterations,plan_s,message), then, with the tracking controller (the 3D controller of\n"
     "tuner/track3d.c: --fis, default cases/tuned_noreplan.fll (tuned without the 2D damping re-plan), on\n"
     "the trolley and hoist, --fis-gantry, default cases/tuned3d.fll if present, else --fis, on the gantry\n"
     "and yaw; --no-tuned: none), its flight of\n"
     "each plan on the case's [plant]: T_land,T_land_over_T_opt (table: T_land, /T_opt), eps_x, eps_y\n"
     "(m; table mm) and skew at touch-down (theta_v + theta_s - the plan's end yaw, deg), the 3D\n"
     "tracking deviation, within (|eps| <= move.landing_tolerance both ways, skew <= 0.24 deg), fly_s.\n"
     "No plot (--d0, --plants, --plot are usage errors there). Exit 1 if a plan fails or the controller\n"
     "misses."},
    {"geomext", cmd_geomext, "rtg geomext --theta-deg T --r R --l L --alpha-deg A [--width A --length B] [--json FILE]",
     "Rotational hoist and geometrical extension of the four-cable suspension for one pose\n"
     "(thesis ch. 3, 4). Frame: X along the spreader length (--length, default 4.938 m), Y along\n"
     "its width (--width, default 1.765 m), Z up. --alpha-deg: swing direction from X; --theta-deg:\n"
     "spreader rotation, counter-clockwise seen from above, |T| <= 90; --r >= 0 and --l in m,\n"
     "l > sqrt(2) R, R = sqrt(A^2 + B^2)/2. JSON to standard output, or atomically to --json FILE.\n"
     "Keys (SI): h_t translational hoist l - sqrt(l^2 - r^2); h_rot_exact vertical part of the exact\n"
     "rotational hoist (cables A-E, C-G kept at l, centre moving along Q'P); h_rot_quadratic the\n"
     "thesis's (l - sqrt(l^2 - 2R^2))(2 theta/pi)^2 times cos(psi); q_exact, q_quadratic, q_r0 the same\n"
     "along Q'P (q_r0: the r = 0 closed form); e_a method [a]: extension l - |DH''| of cable D-H with\n"
     "the other three at length l; e_a_relaxed the same relaxing A-E, B-F, C-G, D-H in turn (null if\n"
     "none exists); extensions method [b]: e_i = l - |chord| of A-E, B-F, C-G, D-H, centre and shape\n"
     "kept, orientation minimising sum e_i^2 (e < 0: cable stretched); delta_b the averaged\n"
     "extension sqrt(e_AE^2 + e_BF^2 + e_CG^2 + e_DH^2) (thesis eq 4.68), rms_b = delta_b/2;\n"
     "F_geom_N = E A delta_b / l (E = 72 GPa, cable diameter 0.024 m); F_cables_N = E A e_i / l."},
    {"fit", cmd_fit, "rtg fit CASE LOG.csv [--set ...] [--from SECONDS] [--out fitted.ini] [--json report.json] [--plot DIR]",
     "Calibrate the model from a crane log: columns t and the motors (x_v y_v theta_v x_T l, replayed through\n"
     "the smoothing spline of [inputs] file) and the measured spreader (x_s y_s z_s; theta_s). Nonlinear\n"
     "least squares (GSL Levenberg-Marquardt) with the exact Jacobian from the CVODES sensitivities estimates,\n"
     "from --from (a time of the log's t column; default its first sample) to the log's end: the swing r_x,\n"
     "v_r_x (and r_y, v_r_y with y_s) at --from, damping_r (damping_alpha with y_s; theta_s, v_theta_s,\n"
     "damping_theta with theta_s), cable_offset (log's l minus the true cable length) and offsets of the\n"
     "measured spreader. Residuals are weighted by [inputs] noise_x_s noise_y_s noise_z_s noise_theta_s_deg\n"
     "(unstated: weight 1 and standard errors scaled by sqrt(chi^2/dof)); [inputs] noise_x_T, noise_l ...\n"
     "set the motors' smoothing. Prints the parameters with standard errors and the residual RMS per\n"
     "column before (the case as given) and after. --out: the fitted case, replayable by rtg simulate\n"
     "([inputs] file, file_from, cable_offset; [initial] swing; [crane] damping); --json: parameters (value,\n"
     "se, initial, unit), residual_rms (before, after, noise), chi2, dof, iterations, seconds; --plot DIR:\n"
     "DIR/fit.png (gnuplot), measured against predicted per column, with fit.dat and fit.gp.\n"
     "Exit 2 for a bad log (too short, a gap, a constant column, no spreader column); 1 if the solver fails."},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

const char *rtg_usage(const char *cmd)
{
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (!strcmp(cmd, commands[i].name))
            return commands[i].usage;
    return "rtg help";
}

static void usage(FILE *f)
{
    fprintf(f, "usage:\n");
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(f, "  %s\n", commands[i].usage);
    fprintf(f, "  rtg help [COMMAND] | rtg --version\n");
}

static int run(int argc, char **argv);

/* Ipopt 3.11 (Debian 12's) reads ./ipopt.opt from the working directory on
 * every solve, after the planner has set its options, and the file's
 * options win: a stray `max_iter 1` there turns every plan into a solver
 * failure with no hint why. The commands that plan say so before they run. */
static void ipopt_opt_note(const char *cmd)
{
    static const char *const planning[] = {"plan", "batch", "tune", "bench", "fuzzy"};
    for (size_t i = 0; i < sizeof planning / sizeof planning[0]; i++)
        if (!strcmp(cmd, planning[i])) {
            if (access("ipopt.opt", F_OK) == 0)
                fprintf(stderr, "rtg: note: ./ipopt.opt is read by Ipopt on every plan and its options override the "
                                "case's [plan] settings (rename it unless that is intended)\n");
            return;
        }
}

/* Every command, then the check of standard output: a CSV or JSON cut by a
 * full disk, /dev/full or a closed pipe is exit 1 with a message, never 0. */
int main(int argc, char **argv)
{
    rtg_malloc_tune();
    /* stdout into a file or a pipe: one 64 KB buffer instead of stdio's 4 KB, so that a help
     * text (unchecked printf) reaches the file whole at exit, where rtg_out_close_stdout sees
     * the write's errno (a write failing mid-text leaves only the stream's error flag: EIO
     * reported where it was ENOSPC, tests/outputs.sh's /dev/full check); a terminal stays
     * line-buffered */
    static char stdout_buf[1 << 16];
    if (!isatty(STDOUT_FILENO))
        setvbuf(stdout, stdout_buf, _IOFBF, sizeof stdout_buf);
    int code = run(argc, argv);
    char err[256];
    if (rtg_out_close_stdout(err, sizeof err) != RTG_OK) {
        rtg_fail(RTG_EXIT_FAIL, "%s", err);
        if (code == RTG_EXIT_OK)
            code = RTG_EXIT_FAIL;
    }
    return code;
}

static int run(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return RTG_EXIT_USAGE;
    }
    rtg_out_cleanup_on_signals();
    const char *name = argv[1];
    if (!strcmp(name, "--version") || !strcmp(name, "version")) {
        printf("rtg %s\n", RTG_VERSION);
        return RTG_EXIT_OK;
    }
    if (!strcmp(name, "help") || !strcmp(name, "--help") || !strcmp(name, "-h")) {
        if (argc > 2) {
            for (size_t i = 0; i < NCOMMANDS; i++)
                if (!strcmp(argv[2], commands[i].name)) {
                    printf("usage: %s\n\n%s\n", commands[i].usage, commands[i].help);
                    return RTG_EXIT_OK;
                }
            return rtg_fail(RTG_EXIT_USAGE, "help: unknown command '%s'", argv[2]);
        }
        usage(stdout);
        return RTG_EXIT_OK;
    }
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (!strcmp(name, commands[i].name)) {
            if (argc > 2 && (!strcmp(argv[2], "--help") || !strcmp(argv[2], "-h"))) {
                printf("usage: %s\n\n%s\n", commands[i].usage, commands[i].help);
                return RTG_EXIT_OK;
            }
            ipopt_opt_note(name);
            return commands[i].run(argc - 1, argv + 1);
        }
    rtg_fail(RTG_EXIT_USAGE, "unknown command '%s'", name);
    usage(stderr);
    return RTG_EXIT_USAGE;
}
