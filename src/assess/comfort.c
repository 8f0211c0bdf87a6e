/* Comfort and accident ratios (paper Eq. 12-18; docs/reference.md §7, §10). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/assess.h"
#include "wvbi/io.h"

/* |c0 + c1 s + c2 s^2|^2 at s = j w. */
static double quad2(double c0, double c1, double c2, double w) {
  const double re = c0 - c2 * w * w, im = c1 * w;
  return re * re + im * im;
}

/* ISO 2631-1 weighting filters (docs/reference.md §7), |H(j 2 pi f)| as the product
 * of its factors' magnitudes (real arithmetic: it is evaluated at every
 * frequency bin of every comfort record). */
double wvbi_assess_weighting(char kind, double f) {
  const double w = 2.0 * M_PI * f;
  const double w1 = 2 * M_PI * 0.4, w2 = 2 * M_PI * 100.0, q = 1.0 / sqrt(2.0);
  /* band limiting: high pass s^2 / (s^2 + w1/q s + w1^2), low pass w2^2 / (s^2 + w2/q s + w2^2) */
  double h2 = quad2(0, 0, 1, w) / quad2(w1 * w1, w1 / q, 1, w) * quad2(w2 * w2, 0, 0, w) / quad2(w2 * w2, w2 / q, 1, w);
  if (kind == 'k') {
    const double w3 = 2 * M_PI * 12.5, w4 = 2 * M_PI * 12.5, q4 = 0.63;
    const double w5 = 2 * M_PI * 2.37, q5 = 0.91, w6 = 2 * M_PI * 3.35, q6 = 0.91;
    /* acceleration-velocity transition, upward step */
    h2 *= quad2(1, 1 / w3, 0, w) / quad2(1, 1 / (q4 * w4), 1 / (w4 * w4), w);
    h2 *= quad2(1, 1 / (q5 * w5), 1 / (w5 * w5), w) / quad2(1, 1 / (q6 * w6), 1 / (w6 * w6), w) * pow(w5 / w6, 4);
  } else {
    const double w3 = 2 * M_PI * 2.0, w4 = 2 * M_PI * 2.0, q4 = 0.63;
    h2 *= quad2(1, 1 / w3, 0, w) / quad2(1, 1 / (q4 * w4), 1 / (w4 * w4), w);
  }
  return sqrt(h2);
}

double wvbi_assess_band_centre(int n) { return pow(10.0, n / 10.0); }

/* The bins of the one-third-octave bands 0.5 .. 80 Hz and |W(f_k)|^2 at each,
 * for both weightings, in the order of the sum of Eq. 14 (band by band). */
struct wvbi_assess_rms {
  size_t n, nb; /* record length, bins in bands */
  double dt;
  size_t *bin;
  double *w2[2];  /* 'd', 'k' */
  double *in, *X; /* two records less their means, their spectra */
  wvbi_core_dft *dft;
};

void wvbi_assess_rms_free(wvbi_assess_rms *w) {
  if (!w) return;
  free(w->bin);
  free(w->w2[0]);
  free(w->w2[1]);
  free(w->in);
  free(w->X);
  wvbi_core_dft_free(w->dft);
  free(w);
}

int wvbi_assess_rms_create(size_t n, double dt, wvbi_assess_rms **out, wvbi_error *err) {
  *out = NULL;
  if (!(dt > 0) || !isfinite(dt))
    return wvbi_error_set(err, WVBI_EINPUT, "weighted RMS: expected a time step > 0 s, found %g", dt);
  wvbi_assess_rms *w = calloc(1, sizeof *w);
  if (!w) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  w->n = n;
  w->dt = dt;
  if (n < 4) { /* a_w = 0 */
    *out = w;
    return WVBI_OK;
  }
  const size_t nh = n / 2 + 1;
  w->bin = malloc(nh * sizeof *w->bin);
  w->w2[0] = malloc(nh * sizeof *w->w2[0]);
  w->w2[1] = malloc(nh * sizeof *w->w2[1]);
  w->in = malloc(2 * n * sizeof *w->in);
  w->X = malloc(4 * nh * sizeof *w->X);
  int rc =
      w->bin && w->w2[0] && w->w2[1] && w->in && w->X ? WVBI_OK : wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  if (!rc) rc = wvbi_core_dft_create(n, &w->dft, err);
  if (rc) {
    wvbi_assess_rms_free(w);
    return rc;
  }
  const double df = 1.0 / ((double)n * dt), fmax = 0.5 / dt;
  for (int band = -3; band <= 19; band++) { /* 0.5 .. 80 Hz */
    const double fc = wvbi_assess_band_centre(band), lo = fc * pow(2.0, -1.0 / 6.0), hi = fc * pow(2.0, 1.0 / 6.0);
    /* a band above the record's bins is skipped before its first bin is made an
     * integer (dt = 1e300 put it at 9e300: out of size_t's range, undefined) */
    const double k0 = ceil(lo / df);
    if (!(k0 <= (double)(n / 2))) continue;
    /* nh bins at most: the bands do not overlap (2^(1/3) > 10^(1/10)) */
    for (size_t k = (size_t)k0; k <= n / 2 && (double)k * df < hi && (double)k * df < fmax && w->nb < nh; k++) {
      const double wd = wvbi_assess_weighting('d', (double)k * df), wk = wvbi_assess_weighting('k', (double)k * df);
      w->bin[w->nb] = k;
      w->w2[0][w->nb] = wd * wd;
      w->w2[1][w->nb] = wk * wk;
      w->nb++;
    }
  }
  *out = w;
  return WVBI_OK;
}

size_t wvbi_assess_rms_length(const wvbi_assess_rms *w) { return w->n; }
double wvbi_assess_rms_dt(const wvbi_assess_rms *w) { return w->dt; }

/* The n samples at a less their mean, into x. */
static void demean(const double *a, size_t n, double *x) {
  double mean = 0.0;
  for (size_t i = 0; i < n; i++) mean += a[i];
  mean /= (double)n;
  for (size_t i = 0; i < n; i++) x[i] = a[i] - mean;
}

/* Eq. 14, 16: a_w from the spectrum X of a record. The one-sided PSD
 * integral over a band = sum over its bins of 2 |X_k|^2 / n^2. */
static double band_rms(const wvbi_assess_rms *w, const double *X, char kind) {
  const size_t n = w->n;
  const double *w2 = w->w2[kind == 'k'];
  double sum = 0.0;
  for (size_t b = 0; b < w->nb; b++) {
    const size_t k = w->bin[b];
    const double mag2 = (X[2 * k] * X[2 * k] + X[2 * k + 1] * X[2 * k + 1]) * ((k == n / 2 && n % 2 == 0) ? 1.0 : 2.0) /
                        ((double)n * (double)n);
    sum += w2[b] * mag2;
  }
  return sqrt(sum);
}

double wvbi_assess_rms_apply(wvbi_assess_rms *w, const double *a, char kind) {
  const size_t n = w->n;
  if (n < 4) return 0.0;
  demean(a, n, w->in);
  wvbi_core_dft_exec(w->dft, 1, w->in, n, w->X, 2 * (n / 2 + 1));
  return band_rms(w, w->X, kind);
}

void wvbi_assess_rms_apply_pair(wvbi_assess_rms *w, const double *a, char kind_a, const double *b, char kind_b,
                                double aw[2]) {
  const size_t n = w->n, ldX = 2 * (n / 2 + 1);
  aw[0] = aw[1] = 0.0;
  if (n < 4) return;
  demean(a, n, w->in);
  demean(b, n, w->in + n);
  /* one complex transform of a + i b when the length goes through Bluestein */
  wvbi_core_dft_exec(w->dft, 2, w->in, n, w->X, ldX);
  aw[0] = band_rms(w, w->X, kind_a);
  aw[1] = band_rms(w, w->X + ldX, kind_b);
}

int wvbi_assess_weighted_rms(const double *a, size_t n, double dt, char kind, double *aw, wvbi_error *err) {
  *aw = 0.0;
  wvbi_assess_rms *w;
  int rc = wvbi_assess_rms_create(n, dt, &w, err);
  if (rc) return rc;
  *aw = wvbi_assess_rms_apply(w, a, kind);
  wvbi_assess_rms_free(w);
  return WVBI_OK;
}

int wvbi_assess_accident(const double *Fz, const double *Fy, const int *leeward, size_t n, double mu, double *eo,
                         double *es) {
  double zl = 0, zw = 0, y = 0;
  for (size_t c = 0; c < n; c++) {
    if (!(Fz[c] > 0)) continue; /* off the road: no vertical or lateral force */
    if (leeward[c])
      zl += Fz[c];
    else
      zw += Fz[c];
    y += Fy[c];
  }
  if (!(zl + zw > 0)) { /* every wheel off the road: no capacity left */
    *eo = *es = 1.0;
    return 1;
  }
  *eo = fabs(zl - zw) / (zl + zw); /* Eq. 12: 1 with a side off the road */
  if (zl > 0 && zw > 0) {
    /* Eq. 13 as read in docs/reference.md §10: the windward wheels slide first; the
     * rest of the lateral demand must be carried by the leeward ones. */
    *es = fmax(0.0, (fabs(y) - mu * zw) / (mu * zl));
    return 0;
  }
  /* One side off the road: the other carries the whole demand (with the
   * windward side off this is Eq. 13 itself). */
  *es = fabs(y) / (mu * (zl + zw));
  return 1;
}

int wvbi_assess_ped_curves_load(const char *csv, wvbi_ped_curves *c, wvbi_error *err) {
  memset(c, 0, sizeof *c);
  wvbi_csv_table t;
  int rc = wvbi_io_csv_read(csv, &t, err);
  if (rc) return rc;
  long ci[3] = {wvbi_io_csv_column(&t, "fc_hz"), wvbi_io_csv_column(&t, "vertical_ms2"),
                wvbi_io_csv_column(&t, "lateral_ms2")};
  if (ci[0] < 0 || ci[1] < 0 || ci[2] < 0)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s:1: expected columns fc_hz,vertical_ms2,lateral_ms2", csv);
  else if (t.n_rows < 1 || t.n_rows > 64)
    rc = wvbi_error_set(err, WVBI_EINPUT, "%s: expected 1 to 64 rows", csv);
  for (size_t r = 0; !rc && r < t.n_rows; r++) {
    if ((rc = wvbi_io_csv_get_double(&t, r, (size_t)ci[0], &c->fc[r], err))) break;
    if ((rc = wvbi_io_csv_get_double(&t, r, (size_t)ci[1], &c->vertical[r], err))) break;
    if ((rc = wvbi_io_csv_get_double(&t, r, (size_t)ci[2], &c->lateral[r], err))) break;
    if (!(c->vertical[r] > 0) || !(c->lateral[r] > 0) || (r > 0 && !(c->fc[r] > c->fc[r - 1])))
      rc = wvbi_error_set(err, WVBI_EINPUT, "%s:%zu: expected increasing fc_hz and admissible accelerations > 0", csv,
                          t.line[r]);
  }
  c->n = rc ? 0 : t.n_rows;
  wvbi_io_csv_table_free(&t);
  return rc;
}
