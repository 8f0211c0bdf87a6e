/* wvbi aero: wind forces on the deck (paper Eq. 9-11): mean forces, buffeting
 * by the linear quasi-steady model, and self-excited forces by the linear
 * unsteady model in the time domain through indicial functions (rational
 * approximation), all projected on the modes; the aeroelastic states are kept
 * in modal coordinates. Conventions: docs/model.md, "Deck aerodynamics". */
#ifndef WVBI_AERO_H
#define WVBI_AERO_H

#include <stddef.h>

#include "wvbi/bridge.h"
#include "wvbi/core.h"
#include "wvbi/wind.h"

#define WVBI_AERO_MAX_POLES 4

/* Static coefficients of the section (normalised by B; moment by B^2) and
 * their slopes per radian, at the reference angle (aerodynamic convention:
 * drag along the wind, lift up, angle and moment nose-up). */
typedef struct wvbi_deck_section {
  double B; /* deck width [m] */
  double C_D, C_L, C_M;
  double dC_D, dC_L, dC_M; /* [1/rad] */
} wvbi_deck_section;

/* Rational (indicial-function) model of the self-excited forces: for force
 * f in {D, L, M} and motion q in {p/B, h/B, theta}:
 *   F_f = 1/2 rho U^2 B_f [A0 q + A1 (B/U) q' + sum_i Ai x_i],
 *   x_i' = -d_i (U/B) x_i + q'   (B_f = B for D, L; B^2 for M). */
typedef struct wvbi_deck_rfa {
  size_t n_poles;
  double d[WVBI_AERO_MAX_POLES];
  double A[3][3][2 + WVBI_AERO_MAX_POLES]; /* A[f][q][0] = A0, [1] = A1, [2+i] = Ai */
} wvbi_deck_rfa;

/* Flat plate with Jones' approximation of Wagner's function for lift and
 * moment (docs/reference.md §6), quasi-steady drag and lateral-motion terms. */
WVBI_API void wvbi_aero_rfa_flat_plate(const wvbi_deck_section *s, wvbi_deck_rfa *rfa);

/* Flutter derivatives H1..H4*, A1..A4* implied by an RFA at reduced
 * frequency K = B omega / U (Scanlan's form, h and lift positive up). */
WVBI_API void wvbi_aero_rfa_flutter_derivatives(const wvbi_deck_rfa *rfa, double K, double H[4], double A[4]);

/* Measured flutter derivatives: K = B omega / U and H1..H4*, A1..A4* in the
 * form of wvbi_aero_rfa_flutter_derivatives (h and lift positive up, theta and
 * moment nose-up for a wind along +y). CSV columns K,H1,H2,H3,H4,A1,A2,A3,A4. */
typedef struct wvbi_flutter_table {
  size_t n;
  double K[64];
  double H[4][64], A[4][64];
} wvbi_flutter_table;

WVBI_API int wvbi_aero_flutter_load(const char *csv, wvbi_flutter_table *t, wvbi_error *err);

/* Fits the lift and moment terms of the rational model to a table (two poles
 * shared by all pairs, least squares); drag and lateral-motion terms are the
 * quasi-steady ones of the section. residual: mean relative squared residual. */
WVBI_API int wvbi_aero_rfa_fit(const wvbi_deck_section *s, const wvbi_flutter_table *t, wvbi_deck_rfa *rfa,
                               double *residual, wvbi_error *err);

/* The deck's wind forces in modal coordinates for one mean speed U. */
typedef struct wvbi_deck_aero {
  size_t n_modes;
  double U, rho;
  double *K_ae; /* n x n: self-excited force = K_ae q + C_ae q' + sum_i E_i z_i */
  double *C_ae;
  size_t n_poles;
  double rate[WVBI_AERO_MAX_POLES]; /* d_i U / B [1/s] */
  double *E[WVBI_AERO_MAX_POLES];
  double *Q_mean;                   /* n: mean modal forces (Eq. 9) */
  double *q_static;                 /* n: static equilibrium under the mean forces */
  double alpha_s_mean, alpha_s_max; /* static torsion over the deck [rad] */
  double *node_u;                   /* n_nodes x n: buffeting weights of u and w (Eq. 10) */
  double *node_w;
  double *tributary; /* n_nodes: tributary lengths [m] */
} wvbi_deck_aero;

WVBI_API int wvbi_aero_deck_create(const wvbi_modes *m, const wvbi_deck_section *s, const wvbi_deck_rfa *rfa,
                                   double rho, double U, wvbi_deck_aero **out, wvbi_error *err);
WVBI_API void wvbi_aero_deck_free(wvbi_deck_aero *a);

/* Buffeting modal forces Q_b(t) = Phi^T f_b (Eq. 10) of a wind record:
 * out[k * n_steps + i] for mode k, step i (float). The wind points must
 * include every deck node. Computed once per (U, record). */
WVBI_API int wvbi_aero_deck_buffeting(const wvbi_deck_aero *a, const wvbi_modes *m, const wvbi_wind_record *w,
                                      float **out, wvbi_error *err);

#endif
