/* wvbi pavement: random road surfaces (paper Stage 1, Eq. 2-4, 19, 21; §3,
 * §5.2, §5.3). Profiles on every wheel line of every lane, mutually correlated
 * by the isotropic surface model, over the upstream platform, the deck and the
 * downstream platform, with flat abutment joints and the disk tyre filter. */
#ifndef WVBI_PAVEMENT_H
#define WVBI_PAVEMENT_H

#include <stddef.h>
#include <stdint.h>

#include "wvbi/core.h"

/* Transverse correlation of the wheel lines. */
typedef enum wvbi_pavement_correlation {
  WVBI_PAVEMENT_ISOTROPIC = 0, /* the isotropic surface (Eq. 3-4, docs/reference.md §4) */
  WVBI_PAVEMENT_FULL,          /* the two lines of a wheel pair identical */
  WVBI_PAVEMENT_UNCORRELATED   /* independent lines */
} wvbi_pavement_correlation;

/* Coherence of two parallel lines rho apart at spatial frequency n on an
 * isotropic surface with G_d ~ n^-w: gamma(x) = 2^(1-nu)/Gamma(nu) x^nu K_nu(x),
 * x = 2 pi n rho, nu = w/2 (x K_1(x) for w = 2). Real; |coherence|^2 = gamma^2. */
WVBI_API double wvbi_pavement_gamma(double x, double waviness);

/* Modified Bessel function K_nu(x), x > 0, real nu >= 0 (numerical integral). */
WVBI_API double wvbi_pavement_bessel_k(double nu, double x);

/* G_d(n0) of ISO 8608 class 'A'..'H': 4^(k+1) 1e-6 m^3 for k = 1 (A) .. 8 (H). */
WVBI_API double wvbi_pavement_class_gd0(char cls);

/* ISO 8608 displacement PSD G_d(n) = G_d(n0) (n/n0)^-w [m^3]. */
WVBI_API double wvbi_pavement_psd(double gd0, double n0, double waviness, double n);

/* Disk model (Eq. 21, as corrected in docs/reference.md §10): height of a rigid wheel
 * of radius R resting on the profile, minus R. r has n points spaced dr;
 * out may not alias r. R = 0 copies r. */
WVBI_API void wvbi_pavement_disk_filter(const float *r, size_t n, double dr, double radius, float *out);

/* One wheel line of the surface. */
typedef struct wvbi_surface_line {
  double y;     /* Offset from the deck centreline [m], +y leeward. */
  int windward; /* 1: the windward line (e - b) of a wheel pair, 0: leeward (e + b). */
  int partner;  /* Index of the other line of its pair (-1 if none). */
} wvbi_surface_line;

/* What a surface is made of: the road, the band, the lines, the length. */
typedef struct wvbi_surface_spec {
  char road[16]; /* class name (A..H, perfect, custom): part of the record's key */
  double gd0;    /* G_d(n0) [m^3]; 0 = perfect (flat) */
  double waviness, n0, n1, nN, dr;
  wvbi_pavement_correlation correlation;
  double x_start;     /* -platform_upstream [m] */
  double deck_length; /* [m]; the downstream platform ends at x_end */
  double x_end;
  double joint_length;
  double misalignment; /* deck level above the platforms [m] */
  uint64_t seed;
  size_t n_lines;
  wvbi_surface_line *lines; /* owned */
  size_t n_radii;           /* distinct wheel radii > 0 to filter for */
  double radii[8];
} wvbi_surface_spec;

/* Sets the wheel lines of spec: for every lane centre e[l] and half track b[q],
 * the windward line e - b and the leeward line e + b, partners of each other
 * (lines shared by two lanes or tracks are kept once); a half track of 0 (a
 * single-track vehicle) gives the lane's centre line alone. Lines must lie
 * within half_width of the centreline. */
WVBI_API int wvbi_pavement_spec_set_lines(wvbi_surface_spec *spec, const double *e, size_t n_lanes, const double *b,
                                          size_t n_b, double half_width, wvbi_error *err);
WVBI_API void wvbi_pavement_spec_free(wvbi_surface_spec *spec);

/* Index of the line at offset y (within 1 mm), or -1. */
WVBI_API long wvbi_pavement_spec_find_line(const wvbi_surface_spec *spec, double y);

/* One record of the surface: every line sampled every dr from x_start. */
typedef struct wvbi_surface {
  size_t n_lines;
  size_t n_points;
  double x0, dr;
  float *r; /* r[line * n_points + i] [m] */
  size_t n_radii;
  double radii[8];
  float *r_filtered; /* r_filtered[(k * n_lines + line) * n_points + i] for radius k */
} wvbi_surface;

/* Generates record `record` (0-based) of the surface. Reproducible from
 * (seed, road, record): independent of every other record and of the order
 * records are made in. */
WVBI_API int wvbi_pavement_surface_generate(const wvbi_surface_spec *spec, uint64_t record, wvbi_surface **out,
                                            wvbi_error *err);
WVBI_API void wvbi_pavement_surface_free(wvbi_surface *s);

/* Road elevation on a line at x (linear between points; constant beyond the
 * ends). radius_index < 0: unfiltered; else the filtered profile of radii[k]. */
WVBI_API double wvbi_pavement_surface_elevation(const wvbi_surface *s, size_t line, int radius_index, double x);
/* The elevation at x and its slope, the central difference over x -/+ dr, in one lookup. */
WVBI_API double wvbi_pavement_surface_elevation_slope(const wvbi_surface *s, size_t line, int radius_index, double x,
                                                      double *slope);
/* A hint that the profile at x will be read soon (the engine asks it for the
 * wheels of a vehicle a few ahead of the one it works on): the lines are
 * megabytes long, and between two steps a wheel's cache line leaves the
 * caches, so without it most lookups wait for memory. No effect on any
 * value. */
WVBI_API void wvbi_pavement_surface_prefetch(const wvbi_surface *s, size_t line, int radius_index, double x);

/* Bytes of one record. */
WVBI_API size_t wvbi_pavement_surface_bytes(const wvbi_surface_spec *spec);

#endif
