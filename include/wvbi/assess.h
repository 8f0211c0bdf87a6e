/* wvbi assess: the performance ratios of paper Stage 3 (Eq. 12-18): accident
 * ratios per vehicle from its contact forces, vehicle users' comfort
 * (ISO 2631-1 weighted acceleration at the centroid and the driver's seat),
 * and pedestrians' comfort over the whole deck from the modal accelerations. */
#ifndef WVBI_ASSESS_H
#define WVBI_ASSESS_H

#include <stddef.h>

#include "wvbi/bridge.h"
#include "wvbi/core.h"
#include "wvbi/engine.h"
#include "wvbi/traffic.h"

/* |W(f)| of the ISO 2631-1 weightings (docs/reference.md §7): kind 'k' (Wk, vertical)
 * or 'd' (Wd, lateral). */
WVBI_API double wvbi_assess_weighting(char kind, double f);

/* Exact one-third-octave centre frequency of band n: 10^(n/10) Hz. */
WVBI_API double wvbi_assess_band_centre(int n);

/* Frequency-weighted RMS a_w of an acceleration record (Eq. 14, 16): band RMS
 * from the PSD (FFT periodogram of the whole record, FFTW3) over the
 * one-third-octave bands 0.5-80 Hz, each frequency weighted by |W(f)|.
 * Returns a_w [m/s^2]. */
WVBI_API int wvbi_assess_weighted_rms(const double *a, size_t n, double dt, char kind, double *aw, wvbi_error *err);

/* The same for many records of n samples at dt: the DFT's set-up, the bands'
 * bins and their weights |W|^2 (both kinds) made once (the same bits as
 * wvbi_assess_weighted_rms). One thread at a time uses a workspace. */
typedef struct wvbi_assess_rms wvbi_assess_rms;
WVBI_API int wvbi_assess_rms_create(size_t n, double dt, wvbi_assess_rms **out, wvbi_error *err);
/* a_w [m/s^2] of the n samples at a. */
WVBI_API double wvbi_assess_rms_apply(wvbi_assess_rms *w, const double *a, char kind);
/* a_w of two records of n samples, a (weighting kind_a) and b (kind_b), into
 * aw[0], aw[1]: the values of wvbi_assess_rms_apply up to rounding, at the
 * cost of one record when the length goes through Bluestein's algorithm
 * (wvbi_core_dft_exec: one complex transform of a + i b). */
WVBI_API void wvbi_assess_rms_apply_pair(wvbi_assess_rms *w, const double *a, char kind_a, const double *b, char kind_b,
                                         double aw[2]);
WVBI_API size_t wvbi_assess_rms_length(const wvbi_assess_rms *w);
WVBI_API double wvbi_assess_rms_dt(const wvbi_assess_rms *w);
WVBI_API void wvbi_assess_rms_free(wvbi_assess_rms *w);

/* Accident ratios at one instant (Eq. 12, 13): overturning by the load
 * transfer ratio |F_ZL - F_ZW| / (F_ZL + F_ZW); side-slip
 * max(0, (|F_YW + F_YL| - mu F_ZW) / (mu F_ZL)) (docs/reference.md §10).
 * A wheel with F_z <= 0 is off the road: its capacity is zero and its F_Y is
 * not counted. Every wheel of one side off the road: overturning 1 (the
 * vehicle is tipping), side-slip |F_Y| / (mu F_Z) of the side on the road;
 * every wheel off the road: both 1 (docs/model.md, "Assessment"). Returns 1
 * in those cases (a whole side off the road), else 0. Finite input gives
 * finite ratios. */
WVBI_API int wvbi_assess_accident(const double *Fz, const double *Fy, const int *leeward, size_t n, double mu,
                                  double *eta_overturning, double *eta_sideslip);

/* Pedestrian admissible base curves fc_hz,vertical_ms2,lateral_ms2. */
typedef struct wvbi_ped_curves {
  size_t n;
  double fc[64], vertical[64], lateral[64];
} wvbi_ped_curves;
WVBI_API int wvbi_assess_ped_curves_load(const char *csv, wvbi_ped_curves *c, wvbi_error *err);

/* Result of one vehicle's trip. Its strings (any length) are the traffic
 * source's and the vehicle registry's: valid until the analysis ends
 * (wvbi_study_analyse returns); a consumer that keeps them copies them. */
typedef struct wvbi_vehicle_result {
  long id;
  const char *name; /* the traffic source's id (SUMO), or NULL */
  const char *model, *vclass;
  int lane, direction;
  double speed_kmh, t_enter, t_exit;
  double eta_overturning, eta_sideslip, eta_accident, eta_comfort_centroid, eta_comfort_driver;
  double t_peak, x_peak;
  int lost_contact;   /* 1: a wheel left the road */
  double t_wheel_off; /* time with at least one wheel off the road [s] */
  int side_off;       /* 1: every wheel of a side (or every wheel) was off the road at once: the
                         accident ratios took their documented values (wvbi_assess_accident) */
  int removed;        /* finalised before the end of the road (the source lost it) */
} wvbi_vehicle_result;

typedef struct wvbi_assess_config {
  double friction; /* mu_c */
  double a_adm;    /* admissible weighted acceleration in vehicles [m/s^2] */
  double dt;
  size_t max_vehicles;     /* slots of the engine */
  size_t max_steps;        /* steps of the record (deck storage) */
  const wvbi_modes *modes; /* NULL: no deck assessment */
  const wvbi_ped_curves *curves;
  double factor[2]; /* frequent, storm */
  size_t n_lines;   /* deck lines: centre, edge1, edge2 ... */
  double line_e[8];
  /* called when a vehicle's trip is assessed */
  int (*on_vehicle)(void *ctx, const wvbi_vehicle_result *r);
  void *ctx;
} wvbi_assess_config;

typedef struct wvbi_assess wvbi_assess;

WVBI_API int wvbi_assess_create(const wvbi_assess_config *cfg, wvbi_assess **out, wvbi_error *err);
WVBI_API void wvbi_assess_free(wvbi_assess *a);
/* The observer to pass to wvbi_traffic_run. */
WVBI_API wvbi_traffic_observer wvbi_assess_observer(wvbi_assess *a);
/* The comfort of each trip (its records' transforms, 2-3 ms of a 100 s
 * trip) as an OpenMP task of the enclosing parallel region, another thread
 * of its team taking it, and the trips passed on to on_vehicle in the order
 * of their exits (the same results as without). Call in that region's
 * thread that runs the traffic; wvbi_assess_flush waits for the tasks and
 * passes on the rest (returns 1 when on_vehicle stopped or memory ran out). */
WVBI_API int wvbi_assess_defer(wvbi_assess *a);
WVBI_API int wvbi_assess_flush(wvbi_assess *a);
/* Clears the deck record for a new analysis. */
WVBI_API void wvbi_assess_reset(wvbi_assess *a);

/* Pedestrian ratios along the deck (Eq. 15) from the modal accelerations of
 * the record: out[(line * n_nodes + node) * 4 + k] with k = lateral storm,
 * vertical storm, lateral frequent, vertical frequent. */
WVBI_API int wvbi_assess_deck(wvbi_assess *a, double *out, wvbi_error *err);

#endif
