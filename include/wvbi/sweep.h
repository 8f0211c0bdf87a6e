/* wvbi sweep: cases and records of a study, with the reuse the architecture
 * asks for: wind factors per U; wind record, buffeting forces and pavement
 * per (U, record), shared by every driving speed. */
#ifndef WVBI_SWEEP_H
#define WVBI_SWEEP_H

#include "wvbi/aero.h"
#include "wvbi/assess.h"
#include "wvbi/engine.h"
#include "wvbi/pavement.h"
#include "wvbi/scenario.h"
#include "wvbi/wind.h"

/* What every record of a scenario at one mean wind speed U shares. */
typedef struct wvbi_study {
  wvbi_scenario *s;          /* not owned */
  const wvbi_modes *m;       /* not owned */
  double U;
  wvbi_vehicle_registry reg;
  wvbi_deck_section section;
  wvbi_deck_rfa rfa;
  wvbi_wind_spec wind_spec;
  wvbi_wind_factors *wind_factors;
  wvbi_deck_aero *aero;
  wvbi_surface_spec surface_spec;
  wvbi_ped_curves curves;
  size_t n_lines;            /* pedestrian lines: centre, edge1, edge2, ... */
  double line_e[8];
  char line_name[8][16];
  double seconds[5];         /* time spent: factors, wind, pavement, dynamics, assessment (callers sum them) */
} wvbi_study;

/* Surface specification for another road, correlation or wheel radius (sweep axes). */
int wvbi_study_surface_spec(const wvbi_study *st, const char *road, wvbi_correlation corr, double wheel_radius,
                            wvbi_surface_spec *out, wvbi_error *err);

int wvbi_study_create(wvbi_scenario *s, const wvbi_modes *m, double U, wvbi_study **out, wvbi_error *err);
void wvbi_study_free(wvbi_study *st);

/* One record: wind, buffeting forces and pavement (reproducible from the seed). */
typedef struct wvbi_record {
  uint64_t r;
  wvbi_wind_record *wind;
  float *buffeting;
  wvbi_surface *surface;
  const wvbi_surface_spec *surface_spec; /* its lines (NULL: the study's) */
  double seconds[2];          /* wind and buffeting, pavement */
} wvbi_record;

int wvbi_record_make(wvbi_study *st, uint64_t r, wvbi_record *rec, wvbi_error *err);
void wvbi_record_free(wvbi_record *rec);

/* Result of one analysis (one case on one record). */
typedef struct wvbi_analysis_result {
  double peak[WVBI_N_RATIOS]; /* over all vehicles; over the whole deck (storm) */
  size_t n_vehicles;
  double *deck;               /* n_lines x n_nodes x 4 pedestrian ratios (owned) */
  double duration;            /* [s] */
  int lost_contact;           /* vehicles that lost contact */
  char traffic_report[256];   /* what the traffic source reported (SUMO: vehicles served, travel time) */
  double seconds[2];          /* dynamics, assessment */
} wvbi_analysis_result;

typedef struct wvbi_analysis_hooks {
  int (*on_vehicle)(void *ctx, const wvbi_vehicle_result *r);
  void *ctx;
  const char *history_prefix; /* time histories written as <prefix>vehicle_history.csv ... (NULL: none) */
  volatile int *stop;         /* set non-zero to stop (signals) */
} wvbi_analysis_hooks;

/* Runs the scenario's traffic at driving speed V on a record. */
int wvbi_study_analyse(wvbi_study *st, const wvbi_record *rec, double speed_kmh, const wvbi_analysis_hooks *hooks,
                       wvbi_analysis_result *out, wvbi_error *err);
void wvbi_analysis_result_free(wvbi_analysis_result *r);

#endif

/* ---- Sweeps: several scenarios x wind speeds x options x records ---------- */
typedef struct wvbi_sweep_options {
  size_t n_scenarios;
  const char *scenarios[16];
  size_t n_u;             double u[64];      /* wind speeds [m/s] */
  size_t n_v;             double v[64];      /* driving speeds of convoy scenarios [km/h] (0: the scenario's) */
  size_t n_roads;         char roads[8][16]; /* (0: the scenario's) */
  size_t n_corr;          wvbi_correlation corr[3];
  size_t n_rw;            double rw[8];      /* wheel radii [m] */
  size_t records;         /* N, or the maximum with records_auto */
  int records_auto;
  const char *out;
  int resume;
  int threads;            /* OpenMP threads (0: 1) */
  volatile int *stop;
} wvbi_sweep_options;

/* Runs the sweep (every case on every record, reusing wind factors per U, wind
 * records and buffeting per (U, record), pavement per (road, correlation,
 * record), SUMO trajectories per scenario), distributing records over MPI
 * ranks and threads; writes cases.csv, summary.csv, cwc.csv, comparison.csv and
 * plots in out. n_failed: analyses that failed (recorded with their reason). */
int wvbi_sweep_run(const wvbi_sweep_options *o, size_t *n_failed, wvbi_error *err);
