/* Turbulent wind field by the spectral representation method (Shinozuka &
 * Deodatis 1991, Appl. Mech. Rev. 44; Deodatis 1996, J. Eng. Mech. 122):
 * for each component c and frequency n_k = k/T, the cross-spectral matrix of
 * the points is S_c(n_k) R_c(n_k) with the exponential coherence
 * R_ij = exp(-a d_ij), a = C_c n_k / U, d_ij the distance of points i and j
 * (docs/reference.md §5); R = L L^T and point j gets
 *   f_j(t) = sum_k sqrt(2 S_c(n_k) dn) sum_{m<=j} L_jm cos(2 pi n_k t + phi_mk),
 * evaluated for all t at once by one inverse real FFT per point (FFTW3).
 * Points share one height, so S_c is the same at every point and only R is
 * factorised; components with the same decay coefficient share factors.
 *
 * Two factorisations behind one interface:
 * - Points on one line (the deck): the exponential correlation along a line is
 *   that of a first-order Markov (Ornstein-Uhlenbeck) process sampled at the
 *   sorted points, so L is known in closed form (Kac, Murdock & Szego 1953,
 *   J. Rational Mech. Anal. 2, for equal spacing; Gillespie 1996, Phys. Rev. E
 *   54, 2084: the exact update over any step): with r_j = exp(-a (x_j - x_{j-1})),
 *   s_1 = 1, s_j = sqrt(1 - r_j^2), L_jm = s_m prod_{i=m+1..j} r_i, whose
 *   inverse is bidiagonal; sum_m L_jm xi_m is the AR(1) recursion
 *   z_1 = xi_1, z_j = r_j z_{j-1} + s_j xi_j. Only r_j is stored; exact, no
 *   jitter, O(points) per frequency.
 * - Points off the line (y, z offsets) or spec.dense: the dense matrix of the
 *   Euclidean distances is factorised by LAPACK dpotrf (with jitter if needed)
 *   and kept as banded float rows. */
#include <complex.h>
#include <fftw3.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wvbi/rng.h"
#include "wvbi/wind.h"

#define FACTOR_DROP 1e-7 /* dense factor entries below this (diagonal ~1) are dropped */

struct wvbi_wind_factors {
  wvbi_wind_spec spec; /* copy (owns x, y, z) */
  size_t n_steps;      /* N = duration / dt */
  size_t n_freq;       /* K: frequencies k = 1..K, n_k = k / (N dt) */
  double *amp;         /* amp[c * K + k - 1] = sqrt(2 S_c(n_k) dn) */
  int group[3];        /* factor set of each component */
  size_t n_groups;
  int markov;       /* 1: closed-form factors of points on one line; 0: dense Cholesky */
  double *r;        /* markov: r[(g * M + j) * K + k - 1] = exp(-a_k (x_j - x_{j-1})), 0 for j = 0 */
  uint32_t *first;  /* dense: first[(g * K + k - 1) * M + j]: first column kept in row j */
  uint64_t *offset; /* dense: where row j's values start in vals */
  float *vals;
  size_t n_vals, cap_vals;
  double max_jitter;
  fftw_plan plan; /* c2r of length N, executed with new arrays */
};

double wvbi_wind_spectrum(int component, double n, double U, double sigma, double L) {
  if (!(U > 0) || !(n > 0)) return 0.0;
  const double x = n * L / U, s2 = sigma * sigma;
  if (component == WVBI_WIND_U) return s2 * 4.0 * (L / U) / pow(1.0 + 70.8 * x * x, 5.0 / 6.0);
  return s2 * 4.0 * (L / U) * (1.0 + 755.2 * x * x) / pow(1.0 + 283.2 * x * x, 11.0 / 6.0);
}

void wvbi_wind_spec_free(wvbi_wind_spec *spec) {
  free(spec->x);
  free(spec->y);
  free(spec->z);
  spec->x = spec->y = spec->z = NULL;
  spec->n_points = 0;
}

void wvbi_wind_factors_free(wvbi_wind_factors *f) {
  if (!f) return;
  if (f->plan) {
    wvbi_core_fftw_lock();
    fftw_destroy_plan(f->plan);
    wvbi_core_fftw_unlock();
  }
  wvbi_wind_spec_free(&f->spec);
  free(f->amp);
  free(f->r);
  free(f->first);
  free(f->offset);
  free(f->vals);
  free(f);
}

size_t wvbi_wind_factors_bytes(const wvbi_wind_factors *f) {
  const size_t rows = f->n_groups * f->n_freq * f->spec.n_points;
  const size_t amp = 3 * f->n_freq * sizeof *f->amp;
  if (f->markov) return rows * sizeof *f->r + amp;
  return rows * (sizeof *f->first + sizeof *f->offset) + f->n_vals * sizeof *f->vals + amp;
}

double wvbi_wind_factors_jitter(const wvbi_wind_factors *f) { return f->max_jitter; }

/* Points on one line parallel to x: no offsets, or the same offset everywhere. */
static int on_one_line(const wvbi_wind_spec *sp) {
  for (size_t j = 1; j < sp->n_points; j++)
    if ((sp->y && sp->y[j] != sp->y[0]) || (sp->z && sp->z[j] != sp->z[0])) return 0;
  return 1;
}

/* Distance of points i and j: |x_i - x_j| on the line, Euclidean with offsets. */
static double distance(const wvbi_wind_spec *sp, size_t i, size_t j) {
  const double dx = sp->x[i] - sp->x[j];
  if (!sp->y && !sp->z) return fabs(dx);
  const double dy = sp->y ? sp->y[i] - sp->y[j] : 0.0, dz = sp->z ? sp->z[i] - sp->z[j] : 0.0;
  return hypot(dx, hypot(dy, dz));
}

/* Closed-form factors of points on one line: r_j = exp(-a_k (x_j - x_{j-1}))
 * per (group, point, frequency); r = 0 at the first point makes s_1 = 1. */
static int factors_markov(wvbi_wind_factors *f, const double *a_unit, wvbi_error *err) {
  const size_t M = f->spec.n_points, K = f->n_freq;
  f->r = malloc((f->n_groups * M * K + 1) * sizeof *f->r);
  if (!f->r) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t g = 0; g < f->n_groups; g++)
    for (size_t j = 0; j < M; j++) {
      double *rj = f->r + (g * M + j) * K;
      const double d = j > 0 ? f->spec.x[j] - f->spec.x[j - 1] : 0.0;
      for (size_t k = 1; k <= K; k++) rj[k - 1] = j > 0 ? exp(-a_unit[g] * (double)k * d) : 0.0;
    }
  return WVBI_OK;
}

static int push_vals(wvbi_wind_factors *f, const double *row, size_t n) {
  if (f->n_vals + n > f->cap_vals) {
    size_t cap = f->cap_vals ? f->cap_vals : 1u << 16;
    while (cap < f->n_vals + n) cap *= 2;
    float *nv = realloc(f->vals, cap * sizeof *nv);
    if (!nv) return -1;
    f->vals = nv;
    f->cap_vals = cap;
  }
  for (size_t i = 0; i < n; i++) f->vals[f->n_vals + i] = (float)row[i];
  f->n_vals += n;
  return 0;
}

/* Factorises R(a) = [exp(-a d_ij)] into lower rows for (g, k). Close points
 * make R nearly singular: a diagonal jitter of 1e-10, then x10 up to 1e-4, is
 * added until dpotrf succeeds (its largest value is reported). */
static int factor_one(wvbi_wind_factors *f, size_t g, size_t k, double a, double *R, double *row, wvbi_error *err) {
  const size_t M = f->spec.n_points, K = f->n_freq;
  double jitter = 0.0;
  lapack_int info;
  for (;;) {
    for (size_t j = 0; j < M; j++)
      for (size_t i = j; i < M; i++) R[i + j * M] = exp(-a * distance(&f->spec, i, j)) + (i == j ? jitter : 0.0);
    info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)M, R, (lapack_int)M);
    if (info == 0 || jitter >= 1e-4) break;
    jitter = jitter > 0 ? jitter * 10 : 1e-10;
  }
  if (info != 0)
    return wvbi_error_set(err, WVBI_ENUMERIC, "wind: coherence matrix not positive at n = %g Hz even with jitter 1e-4",
                          (double)k / ((double)f->n_steps * f->spec.dt));
  if (jitter > f->max_jitter) f->max_jitter = jitter;
  for (size_t j = 0; j < M; j++) {
    size_t first = 0;
    while (first < j && fabs(R[j + first * M]) < FACTOR_DROP) first++;
    for (size_t m = first; m <= j; m++) row[m - first] = R[j + m * M];
    const size_t id = (g * K + k - 1) * M + j;
    f->first[id] = (uint32_t)first;
    f->offset[id] = f->n_vals;
    if (push_vals(f, row, j - first + 1)) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  }
  return WVBI_OK;
}

/* Dense Cholesky factors of every (group, frequency), O(M^3) each. */
static int factors_dense(wvbi_wind_factors *f, const double *a_unit, wvbi_error *err) {
  const size_t M = f->spec.n_points, K = f->n_freq;
  f->first = malloc((f->n_groups * K * M + 1) * sizeof *f->first);
  f->offset = malloc((f->n_groups * K * M + 1) * sizeof *f->offset);
  double *R = malloc(M * M * sizeof *R), *row = malloc(M * sizeof *row);
  int rc = WVBI_OK;
  if (!f->first || !f->offset || !R || !row) rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  for (size_t g = 0; g < f->n_groups && !rc; g++)
    for (size_t k = 1; k <= K && !rc; k++) rc = factor_one(f, g, k, a_unit[g] * (double)k, R, row, err);
  free(R);
  free(row);
  return rc;
}

static int check_spec(const wvbi_wind_spec *spec, wvbi_error *err) {
  if (!(spec->dt > 0) || !(spec->duration > 0) || spec->n_points < 1)
    return wvbi_error_set(err, WVBI_EINPUT, "wind: expected dt > 0, duration > 0 and at least one point");
  for (int c = 0; c < 3; c++)
    if (!(spec->intensity[c] > 0) || !(spec->length[c] > 0) || !(spec->decay[c] > 0))
      return wvbi_error_set(err, WVBI_EINPUT, "wind: intensities, integral lengths and decay coefficients must be > 0");
  for (size_t j = 1; j < spec->n_points; j++)
    if (!(spec->x[j] > spec->x[j - 1]))
      return wvbi_error_set(err, WVBI_EINPUT, "wind: points must be strictly increasing");
  for (size_t j = 0; j < spec->n_points; j++)
    if ((spec->y && !isfinite(spec->y[j])) || (spec->z && !isfinite(spec->z[j])))
      return wvbi_error_set(err, WVBI_EINPUT, "wind: point %zu: offsets y, z must be finite", j);
  return WVBI_OK;
}

static double *copy_or_null(const double *src, size_t n, int *fail) {
  if (!src) return NULL;
  double *d = malloc(n * sizeof *d);
  if (!d)
    *fail = 1;
  else
    memcpy(d, src, n * sizeof *d);
  return d;
}

int wvbi_wind_factors_create(const wvbi_wind_spec *spec, wvbi_wind_factors **out, wvbi_error *err) {
  *out = NULL;
  int rc = check_spec(spec, err);
  if (rc) return rc;
  wvbi_wind_factors *f = calloc(1, sizeof *f);
  if (!f) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  const size_t M = spec->n_points;
  int nomem = 0;
  f->spec = *spec;
  f->spec.x = copy_or_null(spec->x, M, &nomem);
  f->spec.y = copy_or_null(spec->y, M, &nomem);
  f->spec.z = copy_or_null(spec->z, M, &nomem);
  if (nomem) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  f->markov = !spec->dense && on_one_line(spec);
  f->n_steps = (size_t)llround(spec->duration / spec->dt);
  if (f->n_steps < 4) {
    rc = wvbi_error_set(err, WVBI_EINPUT, "wind: duration must span several time steps");
    goto fail;
  }
  const double T = (double)f->n_steps * spec->dt, dn = 1.0 / T;
  f->n_freq = spec->U > 0 ? (size_t)floor(spec->cutoff_hz * T + 1e-9) : 0;
  if (f->n_freq > f->n_steps / 2 - 1) f->n_freq = f->n_steps / 2 - 1;
  const size_t K = f->n_freq;
  /* Components with the same decay coefficient share their factors; a_unit[g]
   * = C dn / U, so that a_k = a_unit k. */
  double a_unit[3] = {0};
  for (int c = 0; c < 3; c++) {
    f->group[c] = (int)f->n_groups;
    for (int p = 0; p < c; p++)
      if (spec->decay[p] == spec->decay[c]) {
        f->group[c] = f->group[p];
        break;
      }
    if (f->group[c] == (int)f->n_groups) a_unit[f->n_groups++] = spec->U > 0 ? spec->decay[c] * dn / spec->U : 0.0;
  }
  f->amp = calloc(3 * K + 1, sizeof *f->amp);
  double *buf = fftw_malloc(f->n_steps * sizeof *buf);
  fftw_complex *spc = fftw_malloc((f->n_steps / 2 + 1) * sizeof *spc);
  if (!f->amp || !buf || !spc) {
    fftw_free(buf);
    fftw_free(spc);
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
    goto fail;
  }
  wvbi_core_fftw_lock();
  f->plan = fftw_plan_dft_c2r_1d((int)f->n_steps, spc, buf, FFTW_ESTIMATE);
  wvbi_core_fftw_unlock();
  fftw_free(buf);
  fftw_free(spc);
  for (int c = 0; c < 3; c++)
    for (size_t k = 1; k <= K; k++) {
      const double S = wvbi_wind_spectrum(c, (double)k * dn, spec->U, spec->intensity[c] * spec->U, spec->length[c]);
      f->amp[(size_t)c * K + k - 1] = sqrt(2.0 * S * dn);
    }
  rc = f->markov ? factors_markov(f, a_unit, err) : factors_dense(f, a_unit, err);
  if (rc) goto fail;
  *out = f;
  return WVBI_OK;
fail:
  wvbi_wind_factors_free(f);
  return rc;
}

void wvbi_wind_record_free(wvbi_wind_record *r) {
  if (!r) return;
  free(r->x);
  wvbi_core_free_large(r->turb, 3 * r->n_points * r->n_steps * sizeof *r->turb);
  free(r);
}

size_t wvbi_wind_record_bytes(const wvbi_wind_spec *spec) {
  return 3 * spec->n_points * (size_t)llround(spec->duration / spec->dt) * sizeof(float);
}

/* Unit phasors exp(i phi_mk), k = 1..K, of point m and component c, as
 * (cos phi, sin phi): what cexp(i phi) returns bit for bit (glibc's cexp is
 * sincos(phi) scaled by exp(0) = 1), without its classification and exp; GCC
 * makes the pair one sincos call. 6 % fewer instructions in a record. */
static void phasors(wvbi_rng_key key, int c, size_t m, size_t K, double *u, double complex *xi) {
  wvbi_core_rng_uniform_run(key, ((uint64_t)c << 32) | m, 1, K, u); /* counters k = 1..K */
  for (size_t k = 1; k <= K; k++) {
    const double phi = 2.0 * M_PI * u[k - 1];
    /* a complex is an array of its real and imaginary parts (C17 6.2.5);
     * CMPLX is not defined for every compiler (clang 14 with glibc) */
    const double re_im[2] = {cos(phi), sin(phi)};
    memcpy(&xi[k - 1], re_im, sizeof re_im);
  }
}

/* One point's series from its spectral coefficients sum_m L_jm xi_m (z). */
static void synth_point(const wvbi_wind_factors *f, const double *amp, const double complex *z, fftw_complex *spc,
                        double *buf, float *dst) {
  const size_t N = f->n_steps, K = f->n_freq;
  memset(spc, 0, (N / 2 + 1) * sizeof *spc);
  for (size_t k = 1; k <= K; k++) spc[k] = 0.5 * amp[k - 1] * z[k - 1]; /* c2r: sum_k A_k cos(2 pi k i / N + phi) */
  fftw_execute_dft_c2r(f->plan, spc, buf);
  for (size_t i = 0; i < N; i++) dst[i] = (float)buf[i];
}

/* Points on one line: z_j = r_j z_{j-1} + s_j xi_j per frequency, s_j =
 * sqrt(1 - r_j^2) as (1 - r)(1 + r) (1 - r is exact for r >= 1/2). */
static void synth_markov(const wvbi_wind_factors *f, wvbi_rng_key key, int c, double *u, double complex *xi,
                         double complex *z, fftw_complex *spc, double *buf, float *out) {
  const size_t M = f->spec.n_points, K = f->n_freq, N = f->n_steps, g = (size_t)f->group[c];
  for (size_t j = 0; j < M; j++) {
    phasors(key, c, j, K, u, xi);
    const double *rj = f->r + (g * M + j) * K;
    for (size_t k = 0; k < K; k++) {
      const double r = rj[k], s = sqrt((1.0 - r) * (1.0 + r));
      z[k] = r * (j > 0 ? z[k] : 0.0) + s * xi[k];
    }
    synth_point(f, f->amp + (size_t)c * K, z, spc, buf, out + ((size_t)c * M + j) * N);
  }
}

/* Dense factors: z_j = sum_{m <= j} L_jm xi_m over the kept band of row j. */
static void synth_dense(const wvbi_wind_factors *f, wvbi_rng_key key, int c, double *u, double complex *xi,
                        double complex *z, fftw_complex *spc, double *buf, float *out) {
  const size_t M = f->spec.n_points, K = f->n_freq, N = f->n_steps, g = (size_t)f->group[c];
  for (size_t m = 0; m < M; m++) phasors(key, c, m, K, u, xi + m * K);
  for (size_t j = 0; j < M; j++) {
    for (size_t k = 1; k <= K; k++) {
      const size_t id = (g * K + k - 1) * M + j, first = f->first[id];
      const float *Lr = f->vals + f->offset[id];
      double complex s = 0.0;
      for (size_t m = first; m <= j; m++) s += (double)Lr[m - first] * xi[m * K + k - 1];
      z[k - 1] = s;
    }
    synth_point(f, f->amp + (size_t)c * K, z, spc, buf, out + ((size_t)c * M + j) * N);
  }
}

int wvbi_wind_record_generate(const wvbi_wind_factors *f, uint64_t record, wvbi_wind_record **out, wvbi_error *err) {
  *out = NULL;
  const size_t M = f->spec.n_points, N = f->n_steps, K = f->n_freq, nh = N / 2 + 1;
  wvbi_wind_record *r = calloc(1, sizeof *r);
  if (!r) return wvbi_error_set(err, WVBI_ENOMEM, "out of memory");
  r->U = f->spec.U;
  r->dt = f->spec.dt;
  r->n_points = M;
  r->n_steps = N;
  r->x = malloc(M * sizeof *r->x);
  /* not zeroed (synthesis writes every value); 238 MB for the default bridge:
   * faulting it in 4 KiB pages took 0.9 s a record on the benchmark VM (58 000
   * faults at ~15 us under its paravirtualised paging; more than the synthesis
   * itself), 0.03 s in the 2 MiB pages of wvbi_core_alloc_large */
  r->turb = wvbi_core_alloc_large(3 * M * N * sizeof *r->turb);
  /* Phasors of one point (closed form) or of all points (dense). */
  double complex *xi = malloc(((f->markov ? 1 : M) * K + 1) * sizeof *xi), *z = malloc((K + 1) * sizeof *z);
  double *u = malloc((K + 1) * sizeof *u);
  fftw_complex *spc = fftw_malloc(nh * sizeof *spc);
  double *buf = fftw_malloc(N * sizeof *buf);
  int rc = WVBI_OK;
  if (!r->x || !r->turb || !xi || !z || !u || !spc || !buf) {
    rc = wvbi_error_set(err, WVBI_ENOMEM, "out of memory for a wind record of %zu points x %zu steps", M, N);
    goto done;
  }
  memcpy(r->x, f->spec.x, M * sizeof *r->x);
  if (K == 0) { /* still air */
    memset(r->turb, 0, 3 * M * N * sizeof *r->turb);
    goto done;
  }
  uint64_t ubits;
  memcpy(&ubits, &f->spec.U, sizeof ubits);
  const wvbi_rng_key key = wvbi_core_rng_key_make(f->spec.seed, WVBI_RNG_WIND, record, ubits);
  for (int c = 0; c < 3; c++) (f->markov ? synth_markov : synth_dense)(f, key, c, u, xi, z, spc, buf, r->turb);
done:
  free(u);
  free(xi);
  free(z);
  fftw_free(spc);
  fftw_free(buf);
  if (rc)
    wvbi_wind_record_free(r);
  else
    *out = r;
  return rc;
}

static void sample(const wvbi_wind_record *r, double x, double t, double out[3], size_t *seg) {
  const size_t M = r->n_points, N = r->n_steps;
  size_t j = 0;
  double fx = 0.0;
  if (M > 1) {
    j = seg ? wvbi_core_find_segment_near(r->x, M, x, *seg) : wvbi_core_find_segment(r->x, M, x);
    if (seg) *seg = j;
    fx = (x - r->x[j]) / (r->x[j + 1] - r->x[j]);
    if (fx < 0) fx = 0;
    if (fx > 1) fx = 1;
  }
  const size_t j1 = M > 1 ? j + 1 : j;
  double u = t / r->dt;
  const double period = (double)N;
  u = fmod(u, period);
  if (u < 0) u += period;
  size_t i0 = (size_t)u;
  if (i0 >= N) i0 = N - 1;
  const double ft = u - (double)i0;
  const size_t i1 = (i0 + 1) % N;
  for (int c = 0; c < 3; c++) {
    const float *a = r->turb + ((size_t)c * M + j) * N, *b = r->turb + ((size_t)c * M + j1) * N;
    const double va = (1 - ft) * a[i0] + ft * a[i1], vb = (1 - ft) * b[i0] + ft * b[i1];
    out[c] = (1 - fx) * va + fx * vb;
  }
  out[0] += r->U;
}

void wvbi_wind_sample(const wvbi_wind_record *r, double x, double t, double out[3]) { sample(r, x, t, out, NULL); }

void wvbi_wind_sample_near(const wvbi_wind_record *r, double x, double t, double out[3], size_t *seg) {
  sample(r, x, t, out, seg);
}

void wvbi_wind_prefetch(const wvbi_wind_record *r, size_t seg, double t) {
  const size_t M = r->n_points, N = r->n_steps;
  const double u = t / r->dt;
  if (!(u >= 0 && u < (double)N) || seg >= M) return; /* the first period only: no fmod here */
  const size_t i = (size_t)u, j1 = seg + 1 < M ? seg + 1 : seg;
  for (size_t c = 0; c < 3; c++) {
    __builtin_prefetch(r->turb + (c * M + seg) * N + i);
    __builtin_prefetch(r->turb + (c * M + j1) * N + i);
  }
}
