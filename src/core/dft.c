/* Forward DFTs of real records of any length, X_k = sum_n x_n e^{-2 pi i n k / N},
 * k = 0 .. N/2, with FFTW_ESTIMATE plans only (deterministic: no timing in
 * the choice of algorithm, so results do not depend on the machine's load).
 *
 * FFTW's estimated plans are fast for lengths whose prime factors are small
 * and up to ~100 x slower for a length with a large prime factor (an analysis
 * of 14002 steps = 2 x 7001: 2 ms a record against 0.03 ms for 14000). Such
 * lengths go through Bluestein's chirp convolution: with w_n = e^{-i pi n^2/N},
 * nk = (n^2 + k^2 - (k - n)^2) / 2 gives X_k = w_k sum_n (x_n w_n) conj(w_{k-n}),
 * a circular convolution over a 7-smooth length M >= 2N - 1 (two FFTs of M
 * per record, the chirp's FFT made once). Two real records share one complex
 * transform (x1 + i x2), separated by X1_k = (Z_k + conj Z_{N-k}) / 2 and
 * X2_k = (Z_k - conj Z_{N-k}) / 2i. Exact up to rounding. */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/core.h"

static size_t largest_prime_factor(size_t n) {
  size_t p = 1;
  for (size_t d = 2; d * d <= n; d++)
    while (n % d == 0) { p = d; n /= d; }
  return n > 1 ? n : p;
}

/* The smallest 7-smooth number >= n. */
static size_t smooth_at_least(size_t n) {
  for (size_t m = n;; m++) {
    size_t r = m;
    for (size_t d = 2; d <= 7; d++)
      while (r % d == 0) r /= d;
    if (r == 1) return m;
  }
}

static int direct(size_t n, size_t count, const double *x, size_t ldx, double *X, size_t ldX, wvbi_error *err) {
  const size_t nh = n / 2 + 1;
  double *in = fftw_malloc(n * sizeof *in);
  fftw_complex *out = fftw_malloc(nh * sizeof *out);
  if (!in || !out) {
    fftw_free(in);
    fftw_free(out);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  wvbi_core_fftw_lock();
  fftw_plan p = fftw_plan_dft_r2c_1d((int)n, in, out, FFTW_ESTIMATE);
  wvbi_core_fftw_unlock();
  for (size_t r = 0; r < count; r++) {
    memcpy(in, x + r * ldx, n * sizeof *in);
    fftw_execute(p);
    memcpy(X + r * ldX, out, nh * sizeof *out);
  }
  wvbi_core_fftw_lock();
  fftw_destroy_plan(p);
  wvbi_core_fftw_unlock();
  fftw_free(in);
  fftw_free(out);
  return WVBI_OK;
}

static int bluestein(size_t n, size_t count, const double *x, size_t ldx, double *X, size_t ldX, wvbi_error *err) {
  const size_t M = smooth_at_least(2 * n - 1), nh = n / 2 + 1;
  double complex *w = malloc(n * sizeof *w);
  fftw_complex *B = fftw_malloc(M * sizeof *B), *a = fftw_malloc(M * sizeof *a);
  if (!w || !B || !a) {
    free(w);
    fftw_free(B);
    fftw_free(a);
    return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  /* chirp, the phase from n^2 mod 2N so that it stays exact for long records */
  for (size_t k = 0; k < n; k++) {
    const unsigned long long q = ((unsigned long long)k * k) % (2ull * n);
    w[k] = cexp(-I * M_PI * (double)q / (double)n);
  }
  wvbi_core_fftw_lock();
  fftw_plan fwd = fftw_plan_dft_1d((int)M, a, a, FFTW_FORWARD, FFTW_ESTIMATE);
  fftw_plan bwd = fftw_plan_dft_1d((int)M, a, a, FFTW_BACKWARD, FFTW_ESTIMATE);
  wvbi_core_fftw_unlock();
  memset(B, 0, M * sizeof *B);
  for (size_t k = 0; k < n; k++) B[k] = conj(w[k]);
  for (size_t k = 1; k < n; k++) B[M - k] = conj(w[k]);
  fftw_execute_dft(fwd, B, B);
  for (size_t k = 0; k < M; k++) B[k] /= (double)M; /* the backward transform's scale */
  for (size_t r = 0; r < count; r += 2) {
    const double *x1 = x + r * ldx, *x2 = r + 1 < count ? x1 + ldx : NULL;
    for (size_t k = 0; k < n; k++) a[k] = (x1[k] + I * (x2 ? x2[k] : 0.0)) * w[k];
    memset(a + n, 0, (M - n) * sizeof *a);
    fftw_execute_dft(fwd, a, a);
    for (size_t k = 0; k < M; k++) a[k] *= B[k];
    fftw_execute_dft(bwd, a, a);
    for (size_t k = 0; k < n; k++) a[k] *= w[k]; /* Z_k, k < N */
    double *X1 = X + r * ldX, *X2 = x2 ? X1 + ldX : NULL;
    for (size_t k = 0; k < nh; k++) {
      const double complex z = a[k], zc = conj(a[(n - k) % n]);
      const double complex y1 = 0.5 * (z + zc);
      X1[2 * k] = creal(y1);
      X1[2 * k + 1] = cimag(y1);
      if (X2) {
        const double complex y2 = -0.5 * I * (z - zc);
        X2[2 * k] = creal(y2);
        X2[2 * k + 1] = cimag(y2);
      }
    }
  }
  wvbi_core_fftw_lock();
  fftw_destroy_plan(fwd);
  fftw_destroy_plan(bwd);
  wvbi_core_fftw_unlock();
  free(w);
  fftw_free(B);
  fftw_free(a);
  return WVBI_OK;
}

int wvbi_core_dft_r2c(size_t n, size_t count, const double *x, size_t ldx, double *X, size_t ldX, wvbi_error *err) {
  if (!n || !count) return WVBI_OK;
  /* FFTW has straight-line codelets up to 13 (and 16, 32, 64) */
  if (largest_prime_factor(n) <= 13) return direct(n, count, x, ldx, X, ldX, err);
  return bluestein(n, count, x, ldx, X, ldX, err);
}
