/* util/hot_text.ld: the closed-loop flight's hot functions in one output section of their own,
 * before .text, starting on a page, in a fixed order (issue 13). Added to GNU ld's default script
 * (INSERT) by CMakeLists.txt, with -ffunction-sections so that each function is its own input
 * section (.text.NAME; a clone .text.NAME.avx2, GCC's split-off cold blocks .text.unlikely.NAME,
 * which stay in .text). Without it the flight's code sat spread over ~400 KB in link order (the
 * tuner's objects first), so that code added anywhere in tuner/track.c moved the engine and the
 * plant model: +-2.5 % of the flight's time from a whole-program shift alone, 8 % when cold code
 * moved. Here nothing before the section moves it (ALIGN), and the engine's and the model's code
 * come first, track.c's last, track_step's AVX2 clone at the end: edits to track.c move only
 * track.c's hot code, edits anywhere else none of it; each function on a 64-byte line (bench_sim's
 * tracking flight 0.96-0.97 of the unordered layout; at 32 or 128 bytes 5-7 % slower than at 64,
 * the default 16 1 % faster than unordered). Placement only: the same code, the same bits.
 * A function renamed here and not in its file just falls back to .text.
 * The order within the two groups (the engine's, the model's and the flight loop's code; track.c's)
 * and the gaps (. = . + 64 n: lines left empty; only where the flight loop is linked, so that
 * a program without it gets no section of padding alone, RWX) spread the lines a period runs over the L1
 * instruction cache's 64 sets (32 KB, 8 ways, 64-byte lines: a line's set is its address's bits
 * 6-11): ~470 lines a period, ~440 of them here, within 512; in the order before (by module) 23 sets
 * held more than 8 of them (up to 12, so that those sets missed every period: cachegrind's I1
 * misses in bench_sim 5 1.31e6, here 0.39e6, bd2ff13 0.56e6), here none more than 8.2:
 * util/hot_layout.py (its docstring: callgrind --dump-instr=yes of `rtg fuzzy cases/ch7.ini --fis
 * cases/tuned.fll`, then an annealing of the sets' load; seed 1, helper flight13e; again after the
 * engine's pair paths and compiled table cells, seed 7 (max 9.1: 447 lines), helper flight13f;
 * again on session 12's merged code with damp_settle, track_td_lead_on and track_damp_calm in,
 * seed 2 of 8 (max 9.0: 461 lines here), README's Measured table). Edits
 * to these functions move their lines: the order is then only a layout; re-run the script and
 * measure side by side. */
SECTIONS
{
  .text.rtg_hot : ALIGN(4096)
  {
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 128 : 0);
    *(.text.fz_flight .text.fz_flight.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 256 : 0);
    *(.text.centroid_exact .text.centroid_exact.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 512 : 0);
    *(.text.fz_saturate .text.fz_saturate.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 64 : 0);
    *(.text.damp_settle .text.damp_settle.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 64 : 0);
    *(.text.crane_rk4 .text.crane_rk4.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 256 : 0);
    *(.text.crane_spreader .text.crane_spreader.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 192 : 0);
    *(.text.fz_engine_process .text.fz_engine_process.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 64 : 0);
    *(.text.camera_read .text.camera_read.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 128 : 0);
    *(.text.tune_cable_settle .text.tune_cable_settle.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 128 : 0);
    *(.text.track_gain_replan .text.track_gain_replan.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 256 : 0);
    *(.text.replan_wind_check .text.replan_wind_check.*)
    . = ALIGN(64);
    *(.text.tune_ref_eval .text.tune_ref_eval.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 512 : 0);
    *(.text.tune_wind_watch_settle_edge .text.tune_wind_watch_settle_edge.*)
    . = ALIGN(64);
    *(.text.track_damp_settle_low .text.track_damp_settle_low.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 128 : 0);
    *(.text.track_reference .text.track_reference.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 192 : 0);
    *(.text.track_cable_replan .text.track_cable_replan.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 256 : 0);
    *(.text.track_td_lead_on .text.track_td_lead_on.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 256 : 0);
    *(.text.track_damp_calm .text.track_damp_calm.*)
    . = ALIGN(64);
    . = . + (DEFINED(fz_flight) ? 128 : 0);
    *(.text.ref_axis .text.ref_axis.*)
    . = ALIGN(64);
    *(.text.track_step.avx2)
  }
}
INSERT BEFORE .text;
