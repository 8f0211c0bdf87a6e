/* wvbi results: what a set of analyses reports, in one place for `wvbi run`
 * and `wvbi sweep` alike (docs/formats.md, "Results"): the record statistics
 * of every case (bootstrap streams, confidence intervals, W95 and the records:
 * auto stop rule; paper §4.1, Eq. 20), critical driving speeds (§5.1), the
 * tables (cases.csv, summary.csv, w95.csv, cwc.csv, comparison.csv), the
 * manifest and the plots (gnuplot templates in data/gnuplot, run without a
 * shell). */
#ifndef WVBI_RESULTS_H
#define WVBI_RESULTS_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"
#include "wvbi/io.h"
#include "wvbi/scenario.h"
#include "wvbi/stats.h"

#define WVBI_RESULTS_BOOTSTRAP_REPS 1000 /* bootstrap replications (paper §4.1) */

/* The curves of a set: cases that differ only in U and V, i.e. one
 * (scenario, road, correlation, wheel radius). */
typedef struct wvbi_results_group {
  const char *scenario; /* scenario name (not owned) */
  int convoy;           /* 1: the driving speed is a case axis (convoy traffic) */
  char road[16];
  wvbi_correlation corr;
  double wheel_radius; /* [m] */
} wvbi_results_group;

/* One case: a group at one mean wind speed and driving speed. */
typedef struct wvbi_results_case {
  size_t group;       /* index in the set's groups */
  size_t iu;          /* index of U in the set's wind speeds */
  double V;           /* driving speed [km/h]; 0: the traffic's own */
  uint64_t seed;      /* master seed of its scenario (bootstrap streams) */
  unsigned auto_mask; /* ratios records: auto waits for (bit per wvbi_ratio) */
  double target_w95;  /* their W95 target */
} wvbi_results_case;

/* The peak ratios of every case on records 1..n_records. */
typedef struct wvbi_results_set {
  size_t n_groups;
  const wvbi_results_group *groups;
  size_t n_u;
  const double *u; /* wind speeds [m/s] */
  size_t n_cases;
  const wvbi_results_case *cases;
  size_t n_records;
  double *peak; /* peak[(case * n_records + r - 1) * WVBI_N_RATIOS + k]; NAN: not analysed */
} wvbi_results_set;

/* Allocates peak (all NAN) for the given cases and records. */
WVBI_API int wvbi_results_set_alloc(wvbi_results_set *rs, size_t n_records, wvbi_error *err);
WVBI_API void wvbi_results_set_free(wvbi_results_set *rs);
WVBI_API double *wvbi_results_peak(const wvbi_results_set *rs, size_t i, size_t r);
/* Records of case i analysed among the first n. */
WVBI_API size_t wvbi_results_count(const wvbi_results_set *rs, size_t i, size_t n);

/* Record statistics of ratio k of case i over the records analysed among the
 * first n, with bootstrap means of `size` draws (0: as many as records). The
 * one rule for the streams: seed of the case's scenario, stream 16 i + k. */
WVBI_API int wvbi_results_stats(const wvbi_results_set *rs, size_t i, int k, size_t n, size_t size, wvbi_stats *out);

/* records: auto: every case has at least 2 records among the first n and W95 <=
 * its target for every ratio of its auto_mask. */
WVBI_API int wvbi_results_targets_met(const wvbi_results_set *rs, size_t n);

/* Critical driving speed of group g at wind speed index iu for ratio k, from
 * the mean ratios over the first n records against V (§5.1); NAN when it does
 * not cross 1; *n_speeds: speeds with data. */
WVBI_API double wvbi_results_critical_speed(const wvbi_results_set *rs, size_t g, size_t iu, int k, size_t n,
                                            size_t *n_speeds);

/* The label of a case in per-vehicle tables: U20_V100 (convoy) or U20_<scenario>. */
WVBI_API void wvbi_results_case_label(const wvbi_results_set *rs, size_t i, char *buf, size_t n);

/* The tables over the first n records (docs/formats.md): cases.csv,
 * summary.csv, w95.csv, w95_max.csv, cwc.csv (convoy groups), and the plot
 * data of the figures that apply. */
WVBI_API int wvbi_results_write_tables(const wvbi_results_set *rs, size_t n, const char *dir, wvbi_error *err);

/* comparison.csv: per-vehicle ratios by scenario, U and vehicle class. The
 * caller opens the table (header), then adds one row per (scenario, U, class,
 * ratio) from the values of its vehicles (sorted in place). */
WVBI_API int wvbi_results_comparison_open(wvbi_csv_writer *w, const char *dir, wvbi_error *err);
WVBI_API void wvbi_results_comparison_row(wvbi_csv_writer *w, const char *scenario, double U, const char *vclass,
                                          const char *ratio, double *values, size_t n);

/* The deck profile of Fig. 12a: the pedestrian ratio k (of the 4 per point,
 * wvbi_assess_deck's order) along the deck lines of the analysis given. */
WVBI_API int wvbi_results_write_deck_profile(const char *dir, const double *x, size_t n_nodes, size_t n_lines,
                                             char (*line_names)[16], const double *deck, wvbi_error *err);

/* The plots that apply to the set (Figs. 5, 8, 12a, 13, 14-15; comparison):
 * each from its template in data/gnuplot, written next to its data so users
 * can edit and rerun it. deck_lines: lines of deck_profile.csv (0: no deck
 * profile); comparison: comparison.csv was written. Every plot is tried; a
 * PNG gnuplot did not finish is removed, and the error names those missing. */
WVBI_API int wvbi_results_plots(const wvbi_results_set *rs, const char *dir, size_t deck_lines, int comparison,
                                wvbi_error *err);

/* What ran, with what, and how long it took (manifest.yaml). */
typedef struct wvbi_results_manifest {
  const char *command; /* run, sweep */
  size_t n_scenarios;
  const wvbi_scenario *const *scenarios;
  const size_t *n_modes;              /* per scenario */
  const char *const *traffic_reports; /* per scenario (NULL or "" : none) */
  size_t n_records;
  const char *stopped;         /* why it stopped early, NULL: all records done */
  size_t n_failed;             /* analyses that failed */
  long steps_at_max_iter;      /* steps whose coupling iteration stopped at max_iter above tol */
  size_t analyses_at_max_iter; /* analyses with such steps */
  double seconds[6];           /* total, wind factors, wind records, pavement, dynamics, assessment */
} wvbi_results_manifest;

/* Writes manifest.yaml (libyaml emitter: every string escaped, enums by name). */
WVBI_API int wvbi_results_write_manifest(const wvbi_results_set *rs, const wvbi_results_manifest *m, const char *dir,
                                         wvbi_error *err);

#endif
