/* Deck wind forces (paper Eq. 9-11; docs/reference.md §6). Aerodynamic convention
 * inside: drag along +y (the wind), lift up (+z), angle theta and moment nose-up
 * for a wind blowing along +y, i.e. theta = -alpha and M_nose-up = -M_x. */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/aero.h"

enum { F_D = 0, F_L, F_M };
enum { Q_P = 0, Q_H, Q_T };

void wvbi_aero_rfa_flat_plate(const wvbi_deck_section *s, wvbi_deck_rfa *r) {
  memset(r, 0, sizeof *r);
  /* Jones: Phi(s) = 1 - 0.165 exp(-0.091 s) - 0.335 exp(-0.6 s), s = U t / B. */
  const double a[2] = {0.165, 0.335}, b[2] = {0.091, 0.6};
  r->n_poles = 2;
  r->d[0] = b[0];
  r->d[1] = b[1];
  const double sa = a[0] + a[1];
  /* drag: quasi-steady (relative wind -p', -h'; angle theta) */
  r->A[F_D][Q_P][1] = -2.0 * s->C_D;
  r->A[F_D][Q_H][1] = -(s->dC_D - s->C_L);
  r->A[F_D][Q_T][0] = s->dC_D;
  /* lift: -2 C_L p'/U + (C_L' + C_D) T{-h'/U} + C_L' T{theta} */
  r->A[F_L][Q_P][1] = -2.0 * s->C_L;
  r->A[F_L][Q_H][1] = -(s->dC_L + s->C_D) * (1.0 - sa);
  r->A[F_L][Q_T][0] = s->dC_L;
  /* moment: -2 C_M p'/U + C_M' T{theta - h'/U} */
  r->A[F_M][Q_P][1] = -2.0 * s->C_M;
  r->A[F_M][Q_H][1] = -s->dC_M * (1.0 - sa);
  r->A[F_M][Q_T][0] = s->dC_M;
  for (int i = 0; i < 2; i++) {
    r->A[F_L][Q_H][2 + i] = -(s->dC_L + s->C_D) * a[i] * b[i];
    r->A[F_L][Q_T][2 + i] = -s->dC_L * a[i];
    r->A[F_M][Q_H][2 + i] = -s->dC_M * a[i] * b[i];
    r->A[F_M][Q_T][2 + i] = -s->dC_M * a[i];
  }
}

/* F(iK) = A0 + A1 iK + sum Ai iK/(iK + d_i) per unit normalised motion. */
static void rfa_eval(const wvbi_deck_rfa *r, int f, int q, double K, double *re, double *im) {
  *re = r->A[f][q][0];
  *im = r->A[f][q][1] * K;
  for (size_t i = 0; i < r->n_poles; i++) {
    const double d = r->d[i], den = K * K + d * d;
    *re += r->A[f][q][2 + i] * K * K / den;
    *im += r->A[f][q][2 + i] * K * d / den;
  }
}

void wvbi_aero_rfa_flutter_derivatives(const wvbi_deck_rfa *r, double K, double H[4], double A[4]) {
  /* Scanlan: L = 1/2 rho U^2 B [K H1 h'/U + K H2 B a'/U + K^2 H3 a + K^2 H4 h/B]
   * with h = h0 e^{i w t}: L/(1/2 rho U^2 B) = K^2 (H4 + i H1) h/B + K^2 (H3 + i H2) a. */
  double re, im;
  rfa_eval(r, F_L, Q_H, K, &re, &im);
  H[3] = re / (K * K);
  H[0] = im / (K * K);
  rfa_eval(r, F_L, Q_T, K, &re, &im);
  H[2] = re / (K * K);
  H[1] = im / (K * K);
  rfa_eval(r, F_M, Q_H, K, &re, &im);
  A[3] = re / (K * K);
  A[0] = im / (K * K);
  rfa_eval(r, F_M, Q_T, K, &re, &im);
  A[2] = re / (K * K);
  A[1] = im / (K * K);
}

void wvbi_aero_deck_free(wvbi_deck_aero *a) {
  if (!a) return;
  free(a->K_ae);
  free(a->C_ae);
  for (size_t i = 0; i < WVBI_AERO_MAX_POLES; i++) free(a->E[i]);
  free(a->Q_mean);
  free(a->q_static);
  free(a->node_u);
  free(a->node_w);
  free(a->tributary);
  free(a);
}

int wvbi_aero_deck_create(const wvbi_modes *m, const wvbi_deck_section *s, const wvbi_deck_rfa *rfa, double rho,
                          double U, wvbi_deck_aero **out, wvbi_error *err) {
  *out = NULL;
  const size_t n = m->n_modes, nn = m->n_nodes;
  wvbi_deck_aero *a = calloc(1, sizeof *a);
  if (!a) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  a->n_modes = n;
  a->U = U;
  a->rho = rho;
  a->n_poles = rfa->n_poles;
  a->K_ae = calloc(n * n, sizeof *a->K_ae);
  a->C_ae = calloc(n * n, sizeof *a->C_ae);
  for (size_t i = 0; i < rfa->n_poles; i++) a->E[i] = calloc(n * n, sizeof *a->E[i]);
  a->Q_mean = calloc(n, sizeof *a->Q_mean);
  a->q_static = calloc(n, sizeof *a->q_static);
  a->node_u = calloc(nn * n, sizeof *a->node_u);
  a->node_w = calloc(nn * n, sizeof *a->node_w);
  a->tributary = calloc(nn, sizeof *a->tributary);
  double *G = calloc(9 * n * n, sizeof *G); /* G[(f*3+q)] modal integrals */
  int rc = WVBI_OK;
  if (!a->K_ae || !a->C_ae || !a->Q_mean || !a->q_static || !a->node_u || !a->node_w || !a->tributary || !G) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  for (size_t i = 0; i < rfa->n_poles; i++)
    if (!a->E[i]) {
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      goto fail;
    }
  for (size_t i = 0; i < nn; i++)
    a->tributary[i] = 0.5 * ((i + 1 < nn ? m->x[i + 1] : m->x[i]) - (i > 0 ? m->x[i - 1] : m->x[i]));
  const double B = s->B, qd = 0.5 * rho * U * U;
  /* motion q~ = sq * phi_c / nq and force on mode j = sf * F * phi_c' (c, c' in p, h, alpha) */
  const double sq[3] = {1.0 / B, 1.0 / B, -1.0}, sf[3] = {1.0, 1.0, -1.0}, Bf[3] = {B, B, B * B};
  for (int f = 0; f < 3; f++)
    for (int q = 0; q < 3; q++)
      for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < n; j++) {
          double g = 0.0;
          for (size_t i = 0; i < nn; i++)
            g += a->tributary[i] * m->phi[(j * nn + i) * 3 + (size_t)f] * m->phi[(k * nn + i) * 3 + (size_t)q];
          G[((size_t)(f * 3 + q) * n + k) * n + j] = g; /* column-major: row j, column k */
        }
  if (U > 0) {
    for (size_t i = 0; i < rfa->n_poles; i++) a->rate[i] = rfa->d[i] * U / B;
    for (int f = 0; f < 3; f++)
      for (int q = 0; q < 3; q++) {
        const double c = qd * Bf[f] * sf[f] * sq[q];
        const double *g = G + (size_t)(f * 3 + q) * n * n;
        for (size_t e = 0; e < n * n; e++) {
          a->K_ae[e] += c * rfa->A[f][q][0] * g[e];
          a->C_ae[e] += c * rfa->A[f][q][1] * (B / U) * g[e];
          for (size_t i = 0; i < rfa->n_poles; i++) a->E[i][e] += c * rfa->A[f][q][2 + i] * g[e];
        }
      }
  }
  /* Mean forces (Eq. 9) and the static equilibrium (K - K_ae) q_s = Q_mean,
   * whose torsion is the static angle alpha_s along the deck. */
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < nn; i++) {
      const double *ph = m->phi + (j * nn + i) * 3;
      a->Q_mean[j] += a->tributary[i] * qd * (B * s->C_D * ph[0] + B * s->C_L * ph[1] - B * B * s->C_M * ph[2]);
    }
  if (U > 0) {
    double *Ks = malloc(n * n * sizeof *Ks);
    lapack_int *piv = malloc(n * sizeof *piv);
    if (!Ks || !piv) {
      free(Ks);
      free(piv);
      rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
      goto fail;
    }
    for (size_t e = 0; e < n * n; e++) Ks[e] = -a->K_ae[e];
    for (size_t j = 0; j < n; j++) {
      const double w = 2 * M_PI * m->freq_hz[j];
      Ks[j + j * n] += w * w;
      a->q_static[j] = a->Q_mean[j];
    }
    lapack_int info =
        LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, Ks, (lapack_int)n, piv, a->q_static, (lapack_int)n);
    free(Ks);
    free(piv);
    if (info) {
      rc = wvbi_error_set(err, WVBI_ENUMERIC,
                          "deck static equilibrium: singular (aerostatic divergence at U = %g m/s?)", U);
      goto fail;
    }
  }
  double sum = 0.0;
  for (size_t i = 0; i < nn; i++) {
    double al = 0.0;
    for (size_t j = 0; j < n; j++) al += m->phi[(j * nn + i) * 3 + 2] * a->q_static[j];
    sum += a->tributary[i] * al;
    if (fabs(al) > fabs(a->alpha_s_max)) a->alpha_s_max = al;
  }
  a->alpha_s_mean = sum / (m->x[nn - 1] - m->x[0]);
  /* Buffeting weights (Eq. 10) at the static angle: coefficients C(alpha_s) = C + C' theta_s. */
  const double th = -a->alpha_s_mean;
  const double CD = s->C_D + s->dC_D * th, CL = s->C_L + s->dC_L * th, CM = s->C_M + s->dC_M * th;
  const double qb = U > 0 ? 0.5 * rho * U * B : 0.0; /* 1/2 rho U^2 B / U */
  for (size_t i = 0; i < nn; i++)
    for (size_t j = 0; j < n; j++) {
      const double *ph = m->phi + (j * nn + i) * 3;
      a->node_u[i * n + j] = a->tributary[i] * qb * (2 * CD * ph[0] + 2 * CL * ph[1] - B * 2 * CM * ph[2]);
      a->node_w[i * n + j] =
          a->tributary[i] * qb * ((s->dC_D - CL) * ph[0] + (s->dC_L + CD) * ph[1] - B * s->dC_M * ph[2]);
    }
  free(G);
  *out = a;
  return WVBI_OK;
fail:
  free(G);
  wvbi_aero_deck_free(a);
  return rc;
}

int wvbi_aero_deck_buffeting(const wvbi_deck_aero *a, const wvbi_modes *m, const wvbi_wind_record *w, float **out,
                             wvbi_error *err) {
  *out = NULL;
  const size_t n = a->n_modes, nn = m->n_nodes, N = w->n_steps;
  size_t first = 0;
  while (first < w->n_points && fabs(w->x[first] - m->x[0]) > 1e-6) first++;
  if (first + nn > w->n_points)
    return wvbi_error_set(err, WVBI_EINTERNAL, "buffeting: the wind points do not include the deck nodes");
  for (size_t i = 0; i < nn; i++)
    if (fabs(w->x[first + i] - m->x[i]) > 1e-6)
      return wvbi_error_set(err, WVBI_EINTERNAL, "buffeting: wind point %zu is not deck node %zu", first + i, i);
  float *q = calloc(n * N, sizeof *q);
  float *wu = malloc(nn * n * sizeof *wu), *ww = malloc(nn * n * sizeof *ww);
  if (!q || !wu || !ww) {
    free(q);
    free(wu);
    free(ww);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory for buffeting forces (%zu modes x %zu steps)", n, N);
  }
  for (size_t e = 0; e < nn * n; e++) {
    wu[e] = (float)a->node_u[e];
    ww[e] = (float)a->node_w[e];
  }
  /* Q (n x N, row-major) = Wu^T (n x nn) U (nn x N) + Ww^T W, with U, W rows of the record. */
  const float *U = w->turb + (0 * w->n_points + first) * N, *W = w->turb + (2 * w->n_points + first) * N;
  cblas_sgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)n, (int)N, (int)nn, 1.0f, wu, (int)n, U, (int)N, 0.0f, q,
              (int)N);
  cblas_sgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)n, (int)N, (int)nn, 1.0f, ww, (int)n, W, (int)N, 1.0f, q,
              (int)N);
  free(wu);
  free(ww);
  *out = q;
  return WVBI_OK;
}
