/* wvbi sweep: several scenarios x wind speeds x driving speeds x roads x
 * correlations x wheel radii x records, with reuse (wind factors per U; wind
 * record and buffeting per (U, record); pavement per (road, correlation, wheel
 * radius, record); one SUMO run per scenario, replayed), threads, ranks
 * sharing an output folder, and resume (docs/sweep.md). `wvbi run` is the
 * one-scenario, one-U sweep that also keeps every vehicle's and deck point's
 * ratios. */
#ifndef WVBI_SWEEP_H
#define WVBI_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"
#include "wvbi/results.h"
#include "wvbi/scenario.h"

/* Processes sharing a sweep (MPI ranks: wvbi/sweep_mpi.h). NULL: this process alone. */
typedef struct wvbi_sweep_comm {
  void *ctx;
  int rank, size;
  void (*barrier)(void *ctx);
  void (*bcast_int)(void *ctx, int *v);                       /* rank 0's value to every rank */
  unsigned long long (*sum)(void *ctx, unsigned long long v); /* the total, at every rank */
} wvbi_sweep_comm;

typedef struct wvbi_sweep_options {
  size_t n_scenarios;
  const char *scenarios[16];
  size_t n_u;
  double u[64]; /* wind speeds [m/s] (required) */
  size_t n_v;
  double v[64]; /* driving speeds of convoy scenarios [km/h]. 0: each scenario's
                   analysis.speeds_kmh, else its convoy speed */
  size_t n_roads;
  char roads[8][16]; /* 0: each scenario's road */
  size_t n_corr;
  wvbi_correlation corr[3]; /* 0: each scenario's correlation */
  size_t n_rw;
  double rw[8];                /* wheel radii [m]. 0: each scenario's */
  size_t records;              /* N, or the most with records_auto */
  int records_auto;            /* add records until every case meets its W95 targets */
  uint64_t seed;               /* master seed for every scenario, when seed_given */
  int seed_given;              /* 0: each scenario's analysis.seed */
  const char *out;             /* output folder (required) */
  int resume;                  /* keep the recorded SUMO traffic of an earlier sweep */
  int fresh;                   /* recompute: remove earlier analyses of these cases first */
  int threads;                 /* OpenMP threads (< 1: 1): workers, one analysis each */
  int analysis_threads;        /* 2: a worker's analysis takes a second thread (the comfort of its trips) when
                                  the process has a core to spare for it (one process, cores >= 2 x
                                  threads); else one. wvbi run: 2 */
  int stop_on_failure;         /* 1: a failed analysis stops the sweep with its error; 0: recorded, the sweep goes on */
  int details;                 /* 1: also vehicles.csv, deck.csv, the deck profile and time histories (wvbi run) */
  int quiet;                   /* 1: no progress on stderr */
  double max_memory;           /* refuse when the estimate exceeds it [bytes] (0: what the machine has) */
  const char *command;         /* for the manifest: "run" or "sweep" */
  const wvbi_sweep_comm *comm; /* NULL: one process */
  volatile int *stop;          /* set non-zero (signal) to stop after the running analyses */
  int setup_only;              /* 1: stop after the set-up (checks, modes, wind factors, SUMO's recordings,
                                  the case folders), before the first analysis; no results written */
} wvbi_sweep_options;

/* What a sweep did. (The Python layer mirrors the first four fields: keep them first.) */
typedef struct wvbi_sweep_report {
  size_t n_failed;        /* analyses that failed (recorded with their reason) */
  size_t n_records;       /* records in the results (every case has records 1..n_records) */
  char stopped[128];      /* why it stopped before the last record ("" when it did not) */
  int interrupted;        /* stopped by *stop */
  long steps_at_max_iter; /* steps of the results' analyses whose coupling iteration stopped at max_iter above tol */
  size_t analyses_at_max_iter; /* analyses with such steps */
  wvbi_results_set results;    /* the peaks of the results (rank 0), freed by wvbi_sweep_report_free */
  wvbi_results_group *groups;
  wvbi_results_case *cases;
  double *u;
  char (*scenario_names)[64];
} wvbi_sweep_report;

/* Runs every case on every record and writes, in o->out, cases.csv,
 * summary.csv, w95.csv, cwc.csv, comparison.csv, manifest.yaml and the plots
 * (rank 0), from the records that every case finished. Returns WVBI_OK also
 * when analyses failed (rep->n_failed) or it was interrupted (rep->interrupted,
 * the finished analyses kept for --resume). */
WVBI_API int wvbi_sweep_run(const wvbi_sweep_options *o, wvbi_sweep_report *rep, wvbi_error *err);
WVBI_API void wvbi_sweep_report_free(wvbi_sweep_report *rep);

/* ---- A sweep from text options (the wvbi command, scripts, Python) ---------- */

typedef struct wvbi_sweep_request wvbi_sweep_request;

WVBI_API wvbi_sweep_request *wvbi_sweep_request_create(void);
WVBI_API void wvbi_sweep_request_free(wvbi_sweep_request *q);
/* Sets an option from text, checked at once; keys as on the command line
 * (--speed-kmh, speed_kmh or speeds_kmh): mode (run: one scenario at one U,
 * with vehicles.csv, deck.csv and time histories, recomputed, stopping at the
 * first failure; sweep: the default), scenario (once per scenario),
 * wind_speeds, speeds_kmh, roads, correlations, wheel_radius (lists: A:B:STEP
 * or x1,x2,...), records (N or auto), seed, threads, max_memory (bytes, or
 * with K, M, G), out, and the flags resume, fresh, details, stop_on_failure,
 * quiet, setup_only (true/false). */
WVBI_API int wvbi_sweep_request_set(wvbi_sweep_request *q, const char *key, const char *value, wvbi_error *err);
/* The options, for what text cannot say (comm, stop). */
WVBI_API wvbi_sweep_options *wvbi_sweep_request_options(wvbi_sweep_request *q);
/* Fills the defaults from the first scenario (run: its U, records and folder;
 * sweep: its sweep section) and checks the request; wvbi_sweep_request_run does it. */
WVBI_API int wvbi_sweep_request_prepare(wvbi_sweep_request *q, wvbi_error *err);
/* Runs it (wvbi_sweep_run); the report stays with the request. */
WVBI_API int wvbi_sweep_request_run(wvbi_sweep_request *q, wvbi_error *err);
/* The report of the last run, or NULL. */
WVBI_API const wvbi_sweep_report *wvbi_sweep_request_report(const wvbi_sweep_request *q);

#endif
