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
 * X2_k = (Z_k - conj Z_{N-k}) / 2i. Exact up to rounding. A wvbi_core_dft holds
 * a length's plans and chirp, so that records of the same length reuse them
 * (the same bits as a transform set up afresh). */
#include <complex.h>
#include <fftw3.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/core.h"

static size_t largest_prime_factor(size_t n) {
  size_t p = 1;
  for (size_t d = 2; d * d <= n; d++)
    while (n % d == 0) {
      p = d;
      n /= d;
    }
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

struct wvbi_core_dft {
  size_t n, M; /* M = 0: FFTW directly */
  fftw_plan p, fwd, bwd;
  double *in; /* direct: the plan's buffers */
  fftw_complex *out;
  double complex *w; /* Bluestein: chirp w_k, conj(w)'s spectrum over M, work */
  fftw_complex *B, *a;
};

/* Freed handles are kept (at most POOL_MAX, the most recent) for the next
 * handle of the same length: every analysis transforms its deck and its
 * vehicles' records, mostly of the lengths of the analysis before (a sweep's
 * speeds repeat), and a Bluestein set-up (chirp, its transform, two plans
 * under the planner's lock) was 1.6 % of a convoy analysis. A handle's
 * transforms do not depend on its history: the same bits as a new one. */
#define POOL_MAX 16
static wvbi_core_dft *pool[POOL_MAX];
static size_t n_pool;
static pthread_mutex_t pool_lock = PTHREAD_MUTEX_INITIALIZER;

static void dft_destroy(wvbi_core_dft *d) {
  if (!d) return;
  wvbi_core_fftw_lock();
  if (d->p) fftw_destroy_plan(d->p);
  if (d->fwd) fftw_destroy_plan(d->fwd);
  if (d->bwd) fftw_destroy_plan(d->bwd);
  wvbi_core_fftw_unlock();
  fftw_free(d->in);
  fftw_free(d->out);
  free(d->w);
  fftw_free(d->B);
  fftw_free(d->a);
  free(d);
}

void wvbi_core_dft_free(wvbi_core_dft *d) {
  if (!d) return;
  wvbi_core_dft *gone = NULL;
  pthread_mutex_lock(&pool_lock);
  if (n_pool == POOL_MAX) gone = pool[--n_pool]; /* the least recently freed */
  memmove(pool + 1, pool, n_pool * sizeof *pool);
  pool[0] = d;
  n_pool++;
  pthread_mutex_unlock(&pool_lock);
  dft_destroy(gone);
}

/* A kept handle of length n, taken out of the pool, or NULL. */
static wvbi_core_dft *pool_take(size_t n) {
  wvbi_core_dft *d = NULL;
  pthread_mutex_lock(&pool_lock);
  for (size_t i = 0; i < n_pool && !d; i++)
    if (pool[i]->n == n) {
      d = pool[i];
      memmove(pool + i, pool + i + 1, (n_pool - i - 1) * sizeof *pool);
      n_pool--;
    }
  pthread_mutex_unlock(&pool_lock);
  return d;
}

size_t wvbi_core_dft_length(const wvbi_core_dft *d) { return d->n; }

int wvbi_core_dft_create(size_t n, wvbi_core_dft **out, wvbi_error *err) {
  *out = NULL;
  if (!n || n > (size_t)INT_MAX / 2)
    return wvbi_error_set(err, WVBI_EINPUT, "DFT: expected a length of 1 to %d, found %zu", INT_MAX / 2, n);
  wvbi_core_dft *d = pool_take(n);
  if (d) {
    *out = d;
    return WVBI_OK;
  }
  if (!(d = calloc(1, sizeof *d))) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  d->n = n;
  /* FFTW has straight-line codelets up to 13 (and 16, 32, 64) */
  if (largest_prime_factor(n) <= 13) {
    d->in = fftw_malloc(n * sizeof *d->in);
    d->out = fftw_malloc((n / 2 + 1) * sizeof *d->out);
    if (!d->in || !d->out) goto oom;
    wvbi_core_fftw_lock();
    d->p = fftw_plan_dft_r2c_1d((int)n, d->in, d->out, FFTW_ESTIMATE);
    wvbi_core_fftw_unlock();
    if (!d->p) goto oom;
    *out = d;
    return WVBI_OK;
  }
  const size_t M = d->M = smooth_at_least(2 * n - 1);
  d->w = malloc(n * sizeof *d->w);
  d->B = fftw_malloc(M * sizeof *d->B);
  d->a = fftw_malloc(M * sizeof *d->a);
  if (!d->w || !d->B || !d->a) goto oom;
  /* chirp, the phase from n^2 mod 2N so that it stays exact for long records */
  for (size_t k = 0; k < n; k++) {
    const unsigned long long q = ((unsigned long long)k * k) % (2ull * n);
    d->w[k] = cexp(-I * M_PI * (double)q / (double)n);
  }
  wvbi_core_fftw_lock();
  d->fwd = fftw_plan_dft_1d((int)M, d->a, d->a, FFTW_FORWARD, FFTW_ESTIMATE);
  d->bwd = fftw_plan_dft_1d((int)M, d->a, d->a, FFTW_BACKWARD, FFTW_ESTIMATE);
  wvbi_core_fftw_unlock();
  if (!d->fwd || !d->bwd) goto oom;
  fftw_complex *B = d->B;
  memset(B, 0, M * sizeof *B);
  for (size_t k = 0; k < n; k++) B[k] = conj(d->w[k]);
  for (size_t k = 1; k < n; k++) B[M - k] = conj(d->w[k]);
  fftw_execute_dft(d->fwd, B, B);
  for (size_t k = 0; k < M; k++) B[k] /= (double)M; /* the backward transform's scale */
  *out = d;
  return WVBI_OK;
oom:
  dft_destroy(d);
  return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
}

void wvbi_core_dft_exec(wvbi_core_dft *d, size_t count, const double *x, size_t ldx, double *X, size_t ldX) {
  const size_t n = d->n, nh = n / 2 + 1, M = d->M;
  if (!M) {
    for (size_t r = 0; r < count; r++) {
      memcpy(d->in, x + r * ldx, n * sizeof *d->in);
      fftw_execute(d->p);
      memcpy(X + r * ldX, d->out, nh * sizeof *d->out);
    }
    return;
  }
  /* complex products in real arithmetic, term for term those of C's complex
   * operators (the same bits, signed zeros too), without their NaN fallback
   * (__muldc3: only for infinite or NaN input) */
  const double *w = (const double *)d->w, *B = (const double *)d->B;
  double *a = (double *)d->a;
  for (size_t r = 0; r < count; r += 2) {
    const double *x1 = x + r * ldx, *x2 = r + 1 < count ? x1 + ldx : NULL;
    for (size_t k = 0; k < n; k++) { /* (x1 + i x2) w_k */
      const double xi = x2 ? x2[k] : 0.0, xr = x1[k] + 0.0 * xi;
      a[2 * k] = xr * w[2 * k] - xi * w[2 * k + 1];
      a[2 * k + 1] = xr * w[2 * k + 1] + xi * w[2 * k];
    }
    memset(a + 2 * n, 0, (M - n) * 2 * sizeof *a);
    fftw_execute_dft(d->fwd, d->a, d->a);
    for (size_t k = 0; k < 2 * M; k += 2) {
      const double ar = a[k], ai = a[k + 1];
      a[k] = ar * B[k] - ai * B[k + 1];
      a[k + 1] = ar * B[k + 1] + ai * B[k];
    }
    fftw_execute_dft(d->bwd, d->a, d->a);
    for (size_t k = 0; k < 2 * n; k += 2) { /* Z_k, k < N */
      const double ar = a[k], ai = a[k + 1];
      a[k] = ar * w[k] - ai * w[k + 1];
      a[k + 1] = ar * w[k + 1] + ai * w[k];
    }
    double *X1 = X + r * ldX, *X2 = x2 ? X1 + ldX : NULL;
    for (size_t k = 0; k < nh; k++) {
      const size_t j = k ? n - k : 0;
      const double zr = a[2 * k], zi = a[2 * k + 1], cr = a[2 * j], ci = -a[2 * j + 1];
      X1[2 * k] = 0.5 * (zr + cr); /* (Z_k + conj Z_{N-k}) / 2 */
      X1[2 * k + 1] = 0.5 * (zi + ci);
      if (X2) { /* -i/2 (Z_k - conj Z_{N-k}), -i/2 as C's -0.5 * I = (-0, -0.5) */
        const double dr = zr - cr, di = zi - ci;
        X2[2 * k] = -0.0 * dr - -0.5 * di;
        X2[2 * k + 1] = -0.0 * di + -0.5 * dr;
      }
    }
  }
}

int wvbi_core_dft_r2c(size_t n, size_t count, const double *x, size_t ldx, double *X, size_t ldX, wvbi_error *err) {
  if (!n || !count) return WVBI_OK;
  wvbi_core_dft *d;
  int rc = wvbi_core_dft_create(n, &d, err);
  if (rc) return rc;
  wvbi_core_dft_exec(d, count, x, ldx, X, ldX);
  wvbi_core_dft_free(d);
  return WVBI_OK;
}
