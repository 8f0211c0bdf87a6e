/* wvbi study: one scenario at one mean wind speed U, with the reuse the
 * architecture asks for: the wind factors per U; the wind record, buffeting
 * forces and pavement per (U, record), shared by every driving speed; and one
 * analysis (one case on one record) at a time. */
#ifndef WVBI_STUDY_H
#define WVBI_STUDY_H

#include <stdint.h>
#include <stdio.h>

#include "wvbi/aero.h"
#include "wvbi/assess.h"
#include "wvbi/engine.h"
#include "wvbi/pavement.h"
#include "wvbi/scenario.h"
#include "wvbi/traffic.h"
#include "wvbi/vehicle.h"
#include "wvbi/wind.h"

/* What every record of a scenario at one mean wind speed U shares. */
typedef struct wvbi_study {
  wvbi_scenario *s;    /* not owned */
  const wvbi_modes *m; /* not owned */
  double U;
  wvbi_vehicle_registry reg;
  wvbi_deck_section section;
  wvbi_deck_rfa rfa;
  wvbi_wind_spec wind_spec;
  wvbi_wind_factors *wind_factors;
  wvbi_deck_aero *aero;
  wvbi_surface_spec surface_spec;
  size_t n_lanes; /* lane centres the traffic drives on: the surface's wheel lines follow them */
  double lane_e[WVBI_MAX_ROAD_LANES];
  wvbi_ped_curves curves;
  size_t n_lines; /* pedestrian lines: centre, edge1, edge2, ... */
  double line_e[8];
  char line_name[8][16];
  double seconds[5]; /* time spent: factors, wind, pavement, dynamics, assessment (callers sum them) */
} wvbi_study;

/* Surface specification for another road, correlation or wheel radius (sweep axes). */
WVBI_API int wvbi_study_surface_spec(const wvbi_study *st, const char *road, wvbi_correlation corr, double wheel_radius,
                                     wvbi_surface_spec *out, wvbi_error *err);

/* The refusal of a scenario without traffic (check, run and sweep alike). */
#define WVBI_STUDY_NO_TRAFFIC "the analysis needs traffic (a traffic section with kind convoy, sumo or replay)"

/* Checks everything an analysis of the scenario will need before any runs:
 * traffic, the vehicle files of its traffic, a wheel line under every wheel, deck
 * points on the deck, the wind record against the modes, the deck's
 * aerodynamics, the pedestrian curves, the convoy at each driving speed
 * within the wind record, a replay file read through, the files a SUMO
 * configuration names. What passes does not fail later for input reasons. */
WVBI_API int wvbi_study_check(const wvbi_scenario *s, const wvbi_modes *m, const double *speeds_kmh, size_t n_speeds,
                              wvbi_error *err);
/* The driving speeds a run or the scenario's own sweep would use (its
 * analysis.speeds_kmh, sweep.speeds_kmh, else the convoy's speed) into v,
 * at most cap: what wvbi check checks. Returns their number. */
WVBI_API size_t wvbi_study_check_speeds(const wvbi_scenario *s, double *v, size_t cap);

/* wvbi traffic inspect: what the mapping of the scenario's SUMO network onto
 * its bridge finds, written to out as text (the axis and the road, the road
 * lanes against the deck's cross-section, every lane on the road) with the
 * warnings (beyond the deck, crossing or merging, off the wheel lines of the
 * road surface a study makes, gaps), their number
 * in *n_warnings; with plot_dir, also plot_dir/network.png. */
WVBI_API int wvbi_study_inspect(wvbi_scenario *s, FILE *out, const char *plot_dir, size_t *n_warnings, wvbi_error *err);

WVBI_API int wvbi_study_create(wvbi_scenario *s, const wvbi_modes *m, double U, wvbi_study **out, wvbi_error *err);
/* The same with the lane centres the traffic drives on given (n_lanes of
 * lane_e, as wvbi_traffic_lanes gives them; copied): they do not depend on U,
 * and a SUMO scenario's come from its network through libsumo, one
 * simulation per process. A sweep finds them once per scenario, before its
 * threads create the studies of every U. lane_e NULL: found here. */
WVBI_API int wvbi_study_create_on_lanes(wvbi_scenario *s, const wvbi_modes *m, double U, const double *lane_e,
                                        size_t n_lanes, wvbi_study **out, wvbi_error *err);
WVBI_API void wvbi_study_free(wvbi_study *st);

/* One record: wind, buffeting forces and pavement (reproducible from the seed). */
typedef struct wvbi_record {
  uint64_t r;
  wvbi_wind_record *wind;
  float *buffeting;
  wvbi_surface *surface;
  const wvbi_surface_spec *surface_spec; /* its lines (NULL: the study's) */
  double seconds[2];                     /* wind and buffeting, pavement */
} wvbi_record;

WVBI_API int wvbi_study_record_make(wvbi_study *st, uint64_t r, wvbi_record *rec, wvbi_error *err);
WVBI_API void wvbi_study_record_free(wvbi_record *rec);

/* Result of one analysis (one case on one record). */
typedef struct wvbi_analysis_result {
  double peak[WVBI_N_RATIOS]; /* over all vehicles; over the whole deck (storm) */
  size_t n_vehicles;
  double *deck;             /* n_lines x n_nodes x 4 pedestrian ratios (owned) */
  double duration;          /* [s] */
  int lost_contact;         /* vehicles that lost contact */
  char traffic_report[256]; /* what the traffic source reported (SUMO: vehicles served, travel time) */
  double seconds[2];        /* dynamics, assessment */
  long steps_at_max_iter;   /* steps whose coupling iteration stopped at max_iter above its tol */
} wvbi_analysis_result;

typedef struct wvbi_analysis_hooks {
  int (*on_vehicle)(void *ctx, const wvbi_vehicle_result *r);
  void *ctx;
  const char *history_prefix; /* time histories written as <prefix>vehicle_history.csv ... (NULL: none) */
  volatile int *stop;         /* set non-zero to stop (signals) */
  int threads;                /* 2: a second thread assesses the comfort of the trips that ended (wvbi_assess_defer) */
} wvbi_analysis_hooks;

/* Runs the scenario's traffic at driving speed V on a record. */
WVBI_API int wvbi_study_analyse(wvbi_study *st, const wvbi_record *rec, double speed_kmh,
                                const wvbi_analysis_hooks *hooks, wvbi_analysis_result *out, wvbi_error *err);
WVBI_API void wvbi_study_result_free(wvbi_analysis_result *r);

#endif
