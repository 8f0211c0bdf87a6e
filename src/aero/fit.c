/* Indicial-function (rational) model fitted to measured flutter derivatives
 * H1..H4*, A1..A4* (Scanlan): for lift and moment against h/B and theta,
 * F(iK) = A0 + A1 iK + sum_i Ai iK / (iK + d_i) with two poles d_i shared by
 * every pair (so the aeroelastic states stay one vector per pole), the A's by
 * linear least squares (LAPACK dgels) for each pole pair of a log grid, and
 * the pair with the smallest relative residual kept (Roger's approximation,
 * as in Chen & Kareem 2000). Drag and lateral-motion terms stay quasi-steady. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/aero.h"
#include "wvbi/io.h"

int wvbi_aero_flutter_load(const char *csv, wvbi_flutter_table *t, wvbi_error *err) {
  memset(t, 0, sizeof *t);
  wvbi_csv_table tab;
  int rc = wvbi_io_csv_read(csv, &tab, err);
  if (rc) return rc;
  static const char *cols[9] = {"K", "H1", "H2", "H3", "H4", "A1", "A2", "A3", "A4"};
  long ci[9];
  for (int k = 0; k < 9; k++)
    if ((ci[k] = wvbi_io_csv_column(&tab, cols[k])) < 0) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: expected columns K,H1,H2,H3,H4,A1,A2,A3,A4, missing %s", csv,
                          cols[k]);
      goto done;
    }
  if (tab.n_rows < 4 || tab.n_rows > 64) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: expected 4 to 64 reduced frequencies, found %zu", csv, tab.n_rows);
    goto done;
  }
  t->n = tab.n_rows;
  for (size_t r = 0; r < tab.n_rows; r++) {
    double v[9];
    for (int k = 0; k < 9; k++)
      if ((rc = wvbi_io_csv_get_double(&tab, r, (size_t)ci[k], &v[k], err))) goto done;
    if (!(v[0] > 0) || (r > 0 && !(v[0] > t->K[r - 1]))) {
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: K must be > 0 and increasing, found %g", csv, tab.line[r], v[0]);
      goto done;
    }
    t->K[r] = v[0];
    for (int k = 0; k < 4; k++) {
      t->H[k][r] = v[1 + k];
      t->A[k][r] = v[5 + k];
    }
  }
done:
  wvbi_io_csv_table_free(&tab);
  return rc;
}

/* Least squares of one pair for poles d: target re[j] + i im[j] at K[j]. */
static double fit_pair(const double *K, const double *re, const double *im, size_t n, const double d[2], double A[4]) {
  const size_t rows = 2 * n, cols = 4;
  double M[2 * 64 * 4], b[2 * 64];
  for (size_t j = 0; j < n; j++) {
    const double k = K[j];
    /* real row: A0 + sum Ai k^2/(k^2+d^2); imaginary row: A1 k + sum Ai k d/(k^2+d^2) */
    M[j + 0 * rows] = 1.0;
    M[j + 1 * rows] = 0.0;
    M[n + j + 0 * rows] = 0.0;
    M[n + j + 1 * rows] = k;
    for (int i = 0; i < 2; i++) {
      const double den = k * k + d[i] * d[i];
      M[j + (2 + (size_t)i) * rows] = k * k / den;
      M[n + j + (2 + (size_t)i) * rows] = k * d[i] / den;
    }
    b[j] = re[j];
    b[n + j] = im[j];
  }
  double Mc[2 * 64 * 4], bc[2 * 64];
  memcpy(Mc, M, rows * cols * sizeof *M);
  memcpy(bc, b, rows * sizeof *b);
  if (LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', (lapack_int)rows, (lapack_int)cols, 1, Mc, (lapack_int)rows, bc,
                    (lapack_int)rows))
    return INFINITY;
  for (size_t c = 0; c < cols; c++) A[c] = bc[c];
  double res = 0, norm = 0;
  for (size_t r = 0; r < rows; r++) {
    double s = 0;
    for (size_t c = 0; c < cols; c++) s += M[r + c * rows] * A[c];
    res += (s - b[r]) * (s - b[r]);
    norm += b[r] * b[r];
  }
  return norm > 0 ? res / norm : res;
}

int wvbi_aero_rfa_fit(const wvbi_deck_section *s, const wvbi_flutter_table *t, wvbi_deck_rfa *rfa, double *residual,
                      wvbi_error *err) {
  wvbi_aero_rfa_flat_plate(s, rfa); /* drag and lateral-motion terms */
  const size_t n = t->n;
  /* targets: lift (H) and moment (A) against h/B (columns 4, 1) and theta (3, 2) */
  double re[4][64], im[4][64];
  for (size_t j = 0; j < n; j++) {
    const double k2 = t->K[j] * t->K[j];
    re[0][j] = k2 * t->H[3][j];
    im[0][j] = k2 * t->H[0][j]; /* L-h */
    re[1][j] = k2 * t->H[2][j];
    im[1][j] = k2 * t->H[1][j]; /* L-theta */
    re[2][j] = k2 * t->A[3][j];
    im[2][j] = k2 * t->A[0][j]; /* M-h */
    re[3][j] = k2 * t->A[2][j];
    im[3][j] = k2 * t->A[1][j]; /* M-theta */
  }
  double grid[16];
  for (int g = 0; g < 16; g++) grid[g] = 0.02 * pow(4.0 / 0.02, g / 15.0);
  double best = INFINITY, bestA[4][4] = {{0}}, bestd[2] = {0};
  for (int a = 0; a < 16; a++)
    for (int b = a + 1; b < 16; b++) {
      const double d[2] = {grid[a], grid[b]};
      double A[4][4], tot = 0;
      for (int p = 0; p < 4; p++) tot += fit_pair(t->K, re[p], im[p], n, d, A[p]);
      if (tot < best) {
        best = tot;
        memcpy(bestA, A, sizeof A);
        memcpy(bestd, d, sizeof d);
      }
    }
  if (!isfinite(best)) return wvbi_error_set(err, WVBI_ENUMERIC, "flutter derivatives: the rational fit failed");
  rfa->n_poles = 2;
  rfa->d[0] = bestd[0];
  rfa->d[1] = bestd[1];
  static const int fq[4][2] = {{1, 1}, {1, 2}, {2, 1}, {2, 2}}; /* (L,h) (L,theta) (M,h) (M,theta) */
  for (int p = 0; p < 4; p++) {
    double *A = rfa->A[fq[p][0]][fq[p][1]];
    A[0] = bestA[p][0];
    A[1] = bestA[p][1];
    A[2] = bestA[p][2];
    A[3] = bestA[p][3];
  }
  if (residual) *residual = best / 4;
  return WVBI_OK;
}
