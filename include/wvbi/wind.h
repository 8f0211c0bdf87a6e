/* wvbi wind: three-dimensional turbulent wind over the deck and the approach
 * platforms (paper Eq. 1, §3; docs/reference.md §5), by the spectral representation
 * method (Shinozuka & Deodatis 1991; Deodatis 1996): per frequency the
 * cross-spectral matrix of all points is factorised (Cholesky: in closed form
 * for points on one line, by LAPACK otherwise) and the field is synthesised
 * with FFTs (FFTW3). u is along the mean wind (+y, mean U), v along the deck
 * (+x), w vertical (+z). */
#ifndef WVBI_WIND_H
#define WVBI_WIND_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"

enum { WVBI_WIND_U = 0, WVBI_WIND_V = 1, WVBI_WIND_W = 2 };

/* One-sided von Karman spectrum S(n) [m^2/s^2/Hz] of component c with
 * standard deviation sigma, integral length L, mean speed U (docs/reference.md §5). */
WVBI_API double wvbi_wind_spectrum(int component, double n, double U, double sigma, double L);

typedef struct wvbi_wind_spec {
  double U;            /* Mean wind speed [m/s] (0: still air). */
  double intensity[3]; /* I_u, I_v, I_w. */
  double length[3];    /* L_u, L_v, L_w [m]. */
  double decay[3];     /* C_u, C_v, C_w of Coh = exp(-C n dx / U). */
  double duration;     /* [s] */
  double dt;           /* Output time step [s]. */
  double cutoff_hz;    /* Highest frequency synthesised [Hz]. */
  uint64_t seed;
  size_t n_points;
  double *x; /* Point positions along x [m], strictly increasing (owned). */
  /* Optional offsets of the points from the line (owned, n_points values each): the coherence then uses
   * the Euclidean distance, and offsets that differ between points take the dense path. */
  double *y; /* Lateral offsets [m]. Default: NULL (on the line). */
  double *z; /* Vertical offsets [m]. Default: NULL (on the line). */
  int dense; /* Testing and validation only: nonzero forces the dense LAPACK path on one line. Default: 0. */
} wvbi_wind_spec;

WVBI_API void wvbi_wind_spec_free(wvbi_wind_spec *spec);

/* Reusable Cholesky factors of the coherence matrices, per component and
 * frequency: they depend only on (U, points, spectra). Points on one line
 * (offsets NULL or the same at every point) and !dense: the closed form of the
 * Markov structure, exact, one double r_j per point (O(points) to make and to
 * apply). Otherwise dense Cholesky (LAPACK dpotrf), stored as banded float
 * rows (entries below 1e-7 of the diagonal dropped). */
typedef struct wvbi_wind_factors wvbi_wind_factors;

WVBI_API int wvbi_wind_factors_create(const wvbi_wind_spec *spec, wvbi_wind_factors **out, wvbi_error *err);
WVBI_API void wvbi_wind_factors_free(wvbi_wind_factors *f);
WVBI_API size_t wvbi_wind_factors_bytes(const wvbi_wind_factors *f);
/* Largest diagonal jitter added to keep a dense factorisation positive (0 if
 * none; always 0 in closed form). */
WVBI_API double wvbi_wind_factors_jitter(const wvbi_wind_factors *f);

/* One record: the turbulence at every point and time step, as float. */
typedef struct wvbi_wind_record {
  double U, dt;
  size_t n_points, n_steps; /* n_steps * dt = duration (the field has that period) */
  double *x;                /* copy of the points */
  float *turb;              /* turb[(c * n_points + j) * n_steps + i] [m/s] */
} wvbi_wind_record;

/* Record `record` (1, 2, ...) for the factors' spec: reproducible from
 * (seed, U, record), independent of other records and of generation order. */
WVBI_API int wvbi_wind_record_generate(const wvbi_wind_factors *f, uint64_t record, wvbi_wind_record **out,
                                       wvbi_error *err);
WVBI_API void wvbi_wind_record_free(wvbi_wind_record *r);
WVBI_API size_t wvbi_wind_record_bytes(const wvbi_wind_spec *spec);

/* Wind (u including U, v, w) at any (x, t) by linear interpolation in space
 * (along x between consecutive points, whatever their offsets) and time;
 * constant beyond the first and last points; t wraps with the record's period. */
WVBI_API void wvbi_wind_sample(const wvbi_wind_record *r, double x, double t, double out[3]);
/* The same, the record's segment looked for first at *seg and its neighbours
 * (a vehicle's from its previous sample), *seg updated: the same values. */
WVBI_API void wvbi_wind_sample_near(const wvbi_wind_record *r, double x, double t, double out[3], size_t *seg);
/* A hint that the record will soon be sampled at time t in segment seg (a
 * vehicle's from its last sample): the cache lines of its two points' three
 * components. No effect on any value. */
WVBI_API void wvbi_wind_prefetch(const wvbi_wind_record *r, size_t seg, double t);

#endif
