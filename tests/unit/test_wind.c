/* Wind field against its targets, for both factorisations (closed form of
 * the Markov structure on one line, dense LAPACK Cholesky): mean and standard
 * deviations per record, von Karman PSD (Welch), exponential coherence at
 * 20 m and 50 m; the two paths against each other; points off the line
 * against the coherence of their Euclidean distance; reproducibility,
 * independence, factor reuse, still air, regularisation, sampling and bad
 * input. */
#include <complex.h>
#include <fftw3.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/wind.h"

#define U0 20.0

/* Points every 10 m on [0, 200] m, then every 25 m to 2700 m (a deck-like line). */
static wvbi_wind_spec make_spec(double U) {
  wvbi_wind_spec sp;
  memset(&sp, 0, sizeof sp);
  sp.U = U;
  const double In[3] = {0.11, 0.08, 0.06}, Ln[3] = {108, 54, 30}, Cn[3] = {10, 6.5, 6.5};
  for (int c = 0; c < 3; c++) {
    sp.intensity[c] = In[c];
    sp.length[c] = Ln[c];
    sp.decay[c] = Cn[c];
  }
  sp.duration = 600.0;
  sp.dt = 0.01;
  sp.cutoff_hz = 5.0;
  sp.seed = 4711;
  sp.x = malloc(200 * sizeof *sp.x);
  size_t n = 0;
  for (double x = 0; x <= 200 + 1e-9; x += 10) sp.x[n++] = x;
  for (double x = 225; x <= 2700 + 1e-9; x += 25) sp.x[n++] = x;
  sp.n_points = n;
  return sp;
}

static wvbi_wind_factors *shared;
static wvbi_wind_spec shared_spec;
static wvbi_wind_record *recs[6];
#define NREC 6

static int setup(void **state) {
  (void)state;
  shared_spec = make_spec(U0);
  if (wvbi_wind_factors_create(&shared_spec, &shared, NULL)) return -1;
  for (int r = 0; r < NREC; r++)
    if (wvbi_wind_record_generate(shared, (uint64_t)(r + 1), &recs[r], NULL)) return -1;
  return 0;
}

static int teardown(void **state) {
  (void)state;
  for (int r = 0; r < NREC; r++) wvbi_wind_record_free(recs[r]);
  wvbi_wind_factors_free(shared);
  wvbi_wind_spec_free(&shared_spec);
  return 0;
}

static const float *series(const wvbi_wind_record *r, int c, size_t j) {
  return r->turb + ((size_t)c * r->n_points + j) * r->n_steps;
}

/* Largest |a - b| over a record relative to the std of a, worst component. */
static double record_diff(const wvbi_wind_record *a, const wvbi_wind_record *b) {
  const size_t n = a->n_points * a->n_steps;
  double worst = 0;
  for (int c = 0; c < 3; c++) {
    const float *p = series(a, c, 0), *q = series(b, c, 0);
    double s2 = 0, dmax = 0;
    for (size_t i = 0; i < n; i++) {
      s2 += (double)p[i] * p[i];
      dmax = fmax(dmax, fabs((double)p[i] - q[i]));
    }
    worst = fmax(worst, dmax / sqrt(s2 / n));
  }
  return worst;
}

/* Per record: the sample mean of u_t and sigma of each component over the
 * record's time and points. The mean of harmonics on the 1/T grid over one
 * period is exactly zero; float storage of the record leaves ~1e-8 sigma, so
 * |mean| <= 1e-5 sigma. Sigma within 10 % of I U: the band [1/T, 5 Hz] holds
 * about 96 % of the von Karman variance (-2 % in sigma) and one 600 s record
 * scatters by a few % (worst measured 4.5 %, both paths). */
static double check_mean_and_sigma(const wvbi_wind_record *rec, const double In[3], const char *label) {
  double worst = 0;
  for (int c = 0; c < 3; c++) {
    double s1 = 0, s2 = 0;
    size_t n = 0;
    for (size_t j = 0; j < rec->n_points; j++) {
      const float *f = series(rec, c, j);
      for (size_t i = 0; i < rec->n_steps; i++) {
        s1 += f[i];
        s2 += (double)f[i] * f[i];
        n++;
      }
    }
    const double mean = s1 / n, sigma = sqrt(s2 / n - mean * mean), target = In[c] * rec->U;
    if (!(fabs(mean) <= 1e-5 * sigma))
      fail_msg("%s component %d: mean %g, expected 0 within 1e-5 sigma", label, c, mean);
    worst = fmax(worst, fabs(sigma / target - 1));
    if (!(fabs(sigma / target - 1) <= 0.10))
      fail_msg("%s component %d: sigma %.3f, target %.3f", label, c, sigma, target);
  }
  return worst;
}

/* Welch spectra (Hann segments of ns steps, 50 % overlap) of one component:
 * auto-spectra summed over some points, and auto- and cross-spectra summed
 * over the pairs of each class (class_of(spec, a, b) = 0, 1, ... or -1). */
typedef int (*pair_class_fn)(const wvbi_wind_spec *sp, size_t a, size_t b);
typedef struct welch {
  size_t ns, kmax, M, nclass, npsd, nseg;
  const size_t *psd_pts;
  double dt, df, w2, *w, *bx;
  fftw_complex *fx;
  fftw_plan plan;
  double complex *X;         /* X[j * kmax + k] of the current segment */
  double *S, *Sa, *Sb, *Sab; /* S[k]; Sa[q * kmax + k] ... */
} welch;

static void welch_init(welch *W, size_t ns, double dt, double f_hi, size_t M, size_t nclass, const size_t *psd_pts,
                       size_t npsd) {
  memset(W, 0, sizeof *W);
  W->ns = ns;
  W->dt = dt;
  W->df = 1.0 / ((double)ns * dt);
  W->M = M;
  W->nclass = nclass;
  W->psd_pts = psd_pts;
  W->npsd = npsd;
  W->kmax = (size_t)(f_hi / W->df);
  W->w = malloc(ns * sizeof *W->w);
  for (size_t i = 0; i < ns; i++) {
    W->w[i] = 0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)ns);
    W->w2 += W->w[i] * W->w[i];
  }
  W->bx = fftw_malloc(ns * sizeof *W->bx);
  W->fx = fftw_malloc((ns / 2 + 1) * sizeof *W->fx);
  W->plan = fftw_plan_dft_r2c_1d((int)ns, W->bx, W->fx, FFTW_ESTIMATE);
  W->X = malloc(M * W->kmax * sizeof *W->X);
  W->S = calloc(W->kmax, sizeof *W->S);
  W->Sa = calloc(nclass * W->kmax, sizeof *W->Sa);
  W->Sb = calloc(nclass * W->kmax, sizeof *W->Sb);
  W->Sab = calloc(nclass * W->kmax, sizeof *W->Sab);
}

static void welch_free(welch *W) {
  fftw_destroy_plan(W->plan);
  fftw_free(W->bx);
  fftw_free(W->fx);
  free(W->w);
  free(W->X);
  free(W->S);
  free(W->Sa);
  free(W->Sb);
  free(W->Sab);
}

static void welch_add(welch *W, const wvbi_wind_record *r, int c, const wvbi_wind_spec *sp, pair_class_fn class_of) {
  const size_t ns = W->ns, K = W->kmax, M = W->M;
  for (size_t s0 = 0; s0 + ns <= r->n_steps; s0 += ns / 2, W->nseg++) {
    for (size_t j = 0; j < M; j++) {
      const float *f = series(r, c, j) + s0;
      for (size_t i = 0; i < ns; i++) W->bx[i] = f[i] * W->w[i];
      fftw_execute(W->plan);
      for (size_t k = 0; k < K; k++) W->X[j * K + k] = W->fx[k];
    }
    for (size_t p = 0; p < W->npsd; p++)
      for (size_t k = 0; k < K; k++) {
        const double complex z = W->X[W->psd_pts[p] * K + k];
        W->S[k] += 2 * W->dt / W->w2 * creal(z * conj(z));
      }
    for (size_t a = 0; a < M; a++)
      for (size_t b = a + 1; b < M; b++) {
        const int q = class_of(sp, a, b);
        if (q < 0) continue;
        for (size_t k = 0; k < K; k++) {
          const double complex za = W->X[a * K + k], zb = W->X[b * K + k];
          W->Sa[q * K + k] += creal(za * conj(za));
          W->Sb[q * K + k] += creal(zb * conj(zb));
          W->Sab[q * K + k] += creal(za * conj(zb));
        }
      }
  }
}

/* Worst relative error of the PSD averaged over octave bands from 0.01 Hz up
 * to f_hi against the von Karman target; fails beyond tol. */
static double psd_worst(const welch *W, int c, double U, double sigma, double L, double f_hi, double tol) {
  double worst = 0;
  for (double lo = 0.01; lo < f_hi; lo *= 2) {
    double est = 0, tgt = 0;
    for (size_t k = (size_t)ceil(lo / W->df); (double)k * W->df < 2 * lo; k++) {
      if (k >= W->kmax) fail_msg("band %g-%g Hz beyond the spectra kept", lo, 2 * lo);
      est += W->S[k] / (double)(W->nseg * W->npsd);
      tgt += wvbi_wind_spectrum(c, (double)k * W->df, U, sigma, L);
    }
    worst = fmax(worst, fabs(est / tgt - 1));
    if (!(fabs(est / tgt - 1) <= tol))
      fail_msg("component %d band %g-%g Hz: PSD %g, target %g", c, lo, 2 * lo, est, tgt);
  }
  return worst;
}

/* Worst error of the co-coherence of pair class q, in half-octave bands from
 * 0.02 to 0.5 Hz, against exp(-C n sep / U); fails beyond tol. */
static double coh_worst(const welch *W, int q, double sep, double C, double U, double tol) {
  const size_t K = W->kmax;
  assert_true(0.5 * sqrt(2.0) <= (double)K * W->df); /* the bands fit in the spectra kept */
  double worst = 0;
  for (double lo = 0.02; lo < 0.5; lo *= sqrt(2.0)) {
    const double hi = lo * sqrt(2.0);
    double sa = 0, sb = 0, sab = 0, tgt = 0;
    size_t cnt = 0;
    for (size_t k = (size_t)ceil(lo / W->df); (double)k * W->df < hi; k++, cnt++) {
      sa += W->Sa[q * K + k];
      sb += W->Sb[q * K + k];
      sab += W->Sab[q * K + k];
      tgt += exp(-C * (double)k * W->df * sep / U);
    }
    if (!cnt) continue;
    const double coh = sab / sqrt(sa * sb);
    tgt /= (double)cnt;
    worst = fmax(worst, fabs(coh - tgt));
    if (!(fabs(coh - tgt) <= tol))
      fail_msg("%g m, band %.3f-%.3f Hz: coherence %.3f, target %.3f", sep, lo, hi, coh, tgt);
  }
  return worst;
}

/* make_spec's pairs 20 m apart on the 10 m grid (class 0) and 50 m apart on the 25 m grid (class 1). */
static int deck_pairs(const wvbi_wind_spec *sp, size_t a, size_t b) {
  const double d = sp->x[b] - sp->x[a];
  if (fabs(d - 20.0) < 1e-9 && sp->x[b] <= 200) return 0;
  if (fabs(d - 50.0) < 1e-9 && sp->x[a] >= 225) return 1;
  return -1;
}

/* All NREC records of f (the given ones, or made one at a time and freed)
 * against the targets of make_spec. Welch over segments of 100 s: PSD in
 * octave bands 0.01-1.28 Hz at 6 far-apart points within 25 % of von Karman
 * (the lowest band is one 0.01 Hz bin averaged over 66 segments x 6 weakly
 * coherent points: about 5 % standard error plus the Hann window's leakage
 * of the steep low-frequency spectrum; worst measured 13.8 % for u);
 * co-coherence of every pair 20 m and 50 m apart within 0.1 of
 * exp(-C n dx / U) in half-octave bands 0.02-0.5 Hz (sampling error of a
 * co-coherence from ~66 segments x 10-50 correlated pairs; worst measured
 * 0.026). */
static void check_targets(const wvbi_wind_factors *f, wvbi_wind_record *const *given, const char *label) {
  const double In[3] = {0.11, 0.08, 0.06}, Ln[3] = {108, 54, 30}, Cn[3] = {10, 6.5, 6.5};
  static const size_t psd_pts[6] = {3, 30, 50, 70, 90, 110};
  const double sep[2] = {20.0, 50.0};
  welch W[3];
  for (int c = 0; c < 3; c++) welch_init(&W[c], 10000, 0.01, 1.3, shared_spec.n_points, 2, psd_pts, 6);
  double worst_sigma = 0;
  for (int r = 0; r < NREC; r++) {
    wvbi_wind_record *rec = given ? given[r] : NULL;
    if (!rec) assert_int_equal(wvbi_wind_record_generate(f, (uint64_t)(r + 1), &rec, NULL), 0);
    worst_sigma = fmax(worst_sigma, check_mean_and_sigma(rec, In, label));
    for (int c = 0; c < 3; c++) welch_add(&W[c], rec, c, &shared_spec, deck_pairs);
    if (!given) wvbi_wind_record_free(rec);
  }
  print_message("%s: worst sigma error over %d records and 3 components: %.1f %%\n", label, NREC, 100 * worst_sigma);
  for (int c = 0; c < 3; c++) {
    const double wp = psd_worst(&W[c], c, U0, In[c] * U0, Ln[c], 1.0, 0.25);
    double wc = 0;
    for (int q = 0; q < 2; q++) wc = fmax(wc, coh_worst(&W[c], q, sep[q], Cn[c], U0, 0.1));
    print_message("%s component %d: worst PSD band error %.1f %%, worst coherence error %.3f\n", label, c, 100 * wp,
                  wc);
    welch_free(&W[c]);
  }
}

static void test_targets_closed_form(void **state) {
  (void)state;
  /* The default path on one line stores one double per (group, frequency, point). */
  const size_t K = 3000, M = shared_spec.n_points;
  assert_int_equal(wvbi_wind_factors_bytes(shared), 2 * K * M * sizeof(double) + 3 * K * sizeof(double));
  assert_true(wvbi_wind_factors_jitter(shared) == 0.0);
  check_targets(shared, recs, "closed form");
}

/* The dense path on the same points (no jitter needed) meets the same
 * targets; its records also stay close to the closed form's (same phases):
 * the dense factor is stored as float and the leading entries of each row
 * below 1e-7 are dropped (the far tail of L_jm ~ exp(-a (x_j - x_m)), in rms
 * below 1e-7 / sqrt(1 - r^2) < 1e-6 with r <= 0.995 on the 10 m grid), on
 * top of the float record's 1 ulp (< 6e-7 sigma): tolerance 5e-6 sigma
 * (largest measured 4.6e-7 sigma). */
static void test_targets_dense(void **state) {
  (void)state;
  wvbi_wind_spec sp = shared_spec;
  sp.dense = 1;
  wvbi_wind_factors *f = NULL;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, NULL), 0);
  assert_true(wvbi_wind_factors_jitter(f) == 0.0);
  assert_true(wvbi_wind_factors_bytes(f) > wvbi_wind_factors_bytes(shared));
  check_targets(f, NULL, "dense");
  wvbi_wind_record *r1 = NULL;
  assert_int_equal(wvbi_wind_record_generate(f, 1, &r1, NULL), 0);
  const double worst = record_diff(recs[0], r1);
  print_message("dense against closed form, record 1: largest difference %.2g sigma\n", worst);
  assert_true(worst <= 5e-6);
  wvbi_wind_record_free(r1);
  wvbi_wind_factors_free(f);
}

/* 21 points at irregular spacing (4.0 to 7.9 m) on 118.7 m, T = 64 s at
 * 0.125 s, 16 frequencies up to 0.25 Hz: R is well conditioned at every
 * frequency (a dx >= 0.020 at the lowest, so its smallest eigenvalue is about
 * 0.01) and its smallest Cholesky entry, the corner exp(-a_16 118.7 m) =
 * 3.6e-7, stays above the 1e-7 drop threshold, so the dense path needs no
 * jitter and keeps every entry (both checked). */
static wvbi_wind_spec make_line_spec(void) {
  wvbi_wind_spec sp = make_spec(U0);
  sp.duration = 64.0;
  sp.dt = 0.125;
  sp.cutoff_hz = 0.25;
  sp.n_points = 21;
  for (size_t j = 0; j < sp.n_points; j++) sp.x[j] = 5.9 * (double)j + 1.3 * sin(1.7 * (double)j);
  return sp;
}

/* The closed form against dense LAPACK on a case where both are exact up to
 * float storage: with the same phases, every field value agrees within 1e-6
 * of the record's std (largest measured 2.8e-7 sigma: the dense factor's
 * float entries, relative 6e-8, and the float record, where values that round
 * differently differ by 1 ulp, 1.2e-7 of a value of up to 5 sigma). A wrong
 * r_j or s_j moves values by O(sigma); another record differs by 5.7 sigma
 * (checked > 1, so the comparison can fail). */
static void test_closed_form_against_dense(void **state) {
  (void)state;
  wvbi_wind_spec sp = make_line_spec();
  const size_t M = sp.n_points, K = 16, G = 2;
  wvbi_wind_factors *fc = NULL, *fd = NULL;
  wvbi_wind_record *rc = NULL, *rd = NULL, *rc2 = NULL;
  assert_int_equal(wvbi_wind_factors_create(&sp, &fc, NULL), 0);
  sp.dense = 1;
  assert_int_equal(wvbi_wind_factors_create(&sp, &fd, NULL), 0);
  assert_true(wvbi_wind_factors_jitter(fc) == 0.0 && wvbi_wind_factors_jitter(fd) == 0.0);
  /* Sizes: closed form 8 bytes per (group, frequency, point); dense 12 bytes
   * of row index per row plus 4 per kept entry, all M (M + 1) / 2 of them. */
  assert_int_equal(wvbi_wind_factors_bytes(fc), G * K * M * 8 + 3 * K * 8);
  assert_int_equal(wvbi_wind_factors_bytes(fd), G * K * M * 12 + G * K * M * (M + 1) / 2 * 4 + 3 * K * 8);
  assert_int_equal(wvbi_wind_record_generate(fc, 7, &rc, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(fd, 7, &rd, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(fc, 8, &rc2, NULL), 0);
  const double d = record_diff(rc, rd), other = record_diff(rc, rc2);
  print_message("closed form against dense: largest difference %.2g sigma (another record: %.2g sigma)\n", d, other);
  assert_true(d <= 1e-6);
  assert_true(other > 1.0);
  wvbi_wind_record_free(rc);
  wvbi_wind_record_free(rd);
  wvbi_wind_record_free(rc2);
  wvbi_wind_factors_free(fc);
  wvbi_wind_factors_free(fd);
  wvbi_wind_spec_free(&sp);
}

/* Zigzag off the line: x every 10 m, (y, z) alternately (0, 0) and
 * (24, 18) m. Neighbours are sqrt(10^2 + 24^2 + 18^2) = 31.6 m apart
 * (class 0), every second point 20 m (class 1). */
static int zigzag_pairs(const wvbi_wind_spec *sp, size_t a, size_t b) {
  (void)sp;
  return b == a + 1 ? 0 : b == a + 2 ? 1 : -1;
}

/* Points off the line take the dense path and meet the coherence of their
 * Euclidean distance: 40 points, 4 records of 600 s at 0.05 s (cut-off 2 Hz),
 * Welch segments of 100 s; tolerance 0.1 as for the deck (sampling error of
 * 44 segments x 38-39 pairs; worst measured 0.040). The same estimate against
 * the distance along x alone (10 m for neighbours) is off by 0.39-0.41 and
 * must be off by more than 0.1, so the test tells the two apart.
 * Equal offsets at every point are on a line: closed form, the same bytes
 * as without offsets. */
static void test_points_off_the_line(void **state) {
  (void)state;
  wvbi_wind_spec sp = make_spec(U0);
  sp.n_points = 40;
  sp.dt = 0.05;
  sp.cutoff_hz = 2.0;
  const size_t M = sp.n_points;
  sp.y = malloc(M * sizeof *sp.y);
  sp.z = malloc(M * sizeof *sp.z);
  for (size_t j = 0; j < M; j++) {
    sp.x[j] = 10.0 * (double)j;
    sp.y[j] = j % 2 ? 24.0 : 0.0;
    sp.z[j] = j % 2 ? 18.0 : 0.0;
  }
  const double Cn[3] = {10, 6.5, 6.5}, sep[2] = {sqrt(1000.0), 20.0};
  static const size_t psd_pts[1] = {0};
  wvbi_wind_factors *f = NULL;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, NULL), 0);
  const size_t K = 1200;
  assert_true(wvbi_wind_factors_bytes(f) > 2 * K * M * 8 + 3 * K * 8); /* not the closed form's size */
  welch W[3];
  for (int c = 0; c < 3; c++) welch_init(&W[c], 2000, sp.dt, 0.75, M, 2, psd_pts, 1);
  for (uint64_t r = 1; r <= 4; r++) {
    wvbi_wind_record *rec = NULL;
    assert_int_equal(wvbi_wind_record_generate(f, r, &rec, NULL), 0);
    for (int c = 0; c < 3; c++) welch_add(&W[c], rec, c, &sp, zigzag_pairs);
    wvbi_wind_record_free(rec);
  }
  for (int c = 0; c < 3; c++) {
    double wc = 0;
    for (int q = 0; q < 2; q++) wc = fmax(wc, coh_worst(&W[c], q, sep[q], Cn[c], U0, 0.1));
    const double along_x = coh_worst(&W[c], 0, 10.0, Cn[c], U0, INFINITY);
    print_message("off the line, component %d: worst coherence error %.3f (against the distance along x: %.3f)\n", c,
                  wc, along_x);
    assert_true(along_x > 0.1);
    welch_free(&W[c]);
  }
  wvbi_wind_factors_free(f);
  /* The same offset everywhere: on a line. */
  for (size_t j = 0; j < M; j++) {
    sp.y[j] = 24.0;
    sp.z[j] = -3.5;
  }
  wvbi_wind_spec line = sp;
  line.y = line.z = NULL;
  wvbi_wind_factors *fo = NULL, *fl = NULL;
  wvbi_wind_record *ro = NULL, *rl = NULL;
  assert_int_equal(wvbi_wind_factors_create(&sp, &fo, NULL), 0);
  assert_int_equal(wvbi_wind_factors_create(&line, &fl, NULL), 0);
  assert_int_equal(wvbi_wind_factors_bytes(fo), 2 * K * M * 8 + 3 * K * 8);
  assert_int_equal(wvbi_wind_record_generate(fo, 1, &ro, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(fl, 1, &rl, NULL), 0);
  assert_memory_equal(ro->turb, rl->turb, 3 * M * ro->n_steps * sizeof(float));
  wvbi_wind_record_free(ro);
  wvbi_wind_record_free(rl);
  wvbi_wind_factors_free(fo);
  wvbi_wind_factors_free(fl);
  wvbi_wind_spec_free(&sp);
}

static double corr_increments(const float *a, const float *b, size_t n) {
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 1; i < n; i++) {
    double x = (double)a[i] - a[i - 1], y = (double)b[i] - b[i - 1];
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  return sab / sqrt(saa * sbb);
}

static void test_reproducible_and_independent(void **state) {
  (void)state;
  const size_t bytes = 3 * recs[0]->n_points * recs[0]->n_steps * sizeof(float);
  /* A fresh factorisation gives the same record as the cached factors (record
   * 3 was made after records 1 and 2 with the shared factors). */
  wvbi_wind_factors *fresh = NULL;
  wvbi_wind_record *r3 = NULL;
  assert_int_equal(wvbi_wind_factors_create(&shared_spec, &fresh, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(fresh, 3, &r3, NULL), 0);
  assert_memory_equal(r3->turb, recs[2]->turb, bytes);
  wvbi_wind_record_free(r3);
  wvbi_wind_factors_free(fresh);
  /* Different records are uncorrelated; so are records at another U. */
  for (int c = 0; c < 3; c++)
    assert_true(fabs(corr_increments(series(recs[0], c, 40), series(recs[1], c, 40), recs[0]->n_steps)) < 0.03);
  wvbi_wind_spec sp2 = make_spec(25.0);
  sp2.n_points = 3;
  wvbi_wind_factors *f2 = NULL;
  wvbi_wind_record *o = NULL;
  assert_int_equal(wvbi_wind_factors_create(&sp2, &f2, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(f2, 1, &o, NULL), 0);
  assert_true(fabs(corr_increments(series(recs[0], 0, 0), series(o, 0, 0), o->n_steps)) < 0.03);
  wvbi_wind_record_free(o);
  wvbi_wind_factors_free(f2);
  wvbi_wind_spec_free(&sp2);
}

static void test_still_air_and_close_points(void **state) {
  (void)state;
  wvbi_wind_spec sp = make_spec(0.0);
  wvbi_wind_factors *f = NULL;
  wvbi_wind_record *r = NULL;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(f, 1, &r, NULL), 0);
  double v[3];
  wvbi_wind_sample(r, 123.4, 56.7, v);
  assert_true(v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0);
  wvbi_wind_record_free(r);
  wvbi_wind_factors_free(f);
  /* Points 1e-300 m apart: an exactly singular coherence matrix (exp(-a dx) = 1).
   * The closed form needs no regularisation: r = 1, s = 0, the same series
   * bit for bit; the point 5 m away differs. */
  sp.U = 30.0;
  sp.n_points = 4;
  sp.x[0] = 0.0;
  sp.x[1] = 1e-300;
  sp.x[2] = 2e-300;
  sp.x[3] = 5.0;
  sp.duration = 120;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(f, 1, &r, NULL), 0);
  assert_true(wvbi_wind_factors_jitter(f) == 0.0);
  const size_t nbytes = r->n_steps * sizeof(float);
  for (int c = 0; c < 3; c++) {
    assert_memory_equal(series(r, c, 0), series(r, c, 1), nbytes);
    assert_memory_equal(series(r, c, 0), series(r, c, 2), nbytes);
    assert_memory_not_equal(series(r, c, 0), series(r, c, 3), nbytes);
  }
  wvbi_wind_record_free(r);
  wvbi_wind_factors_free(f);
  /* The dense path regularises with a diagonal jitter; all values stay
   * finite and the lines nearly identical (correlation of increments > 0.999:
   * jitter <= 1e-4 leaves a relative independent part of order 1e-2 in
   * amplitude). */
  sp.dense = 1;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(f, 1, &r, NULL), 0);
  for (size_t i = 0; i < 3 * r->n_points * r->n_steps; i++) assert_true(isfinite(r->turb[i]));
  print_message("close points, dense: jitter %g\n", wvbi_wind_factors_jitter(f));
  assert_true(wvbi_wind_factors_jitter(f) > 0 && wvbi_wind_factors_jitter(f) <= 1e-4);
  assert_true(corr_increments(series(r, 0, 0), series(r, 0, 1), r->n_steps) > 0.999);
  wvbi_wind_record_free(r);
  wvbi_wind_factors_free(f);
  wvbi_wind_spec_free(&sp);
}

static void test_sampling(void **state) {
  (void)state;
  const wvbi_wind_record *r = recs[0];
  const size_t N = r->n_steps;
  /* x = 13.7 between points 1 (10 m) and 2 (20 m); t between steps 1234 and 1235. */
  const double x = 13.7, t = 12.3456;
  const double fx = 0.37, ft = (t / 0.01) - 1234;
  double v[3];
  wvbi_wind_sample(r, x, t, v);
  for (int c = 0; c < 3; c++) {
    const float *a = series(r, c, 1), *b = series(r, c, 2);
    const double want = (1 - fx) * ((1 - ft) * a[1234] + ft * a[1235]) + fx * ((1 - ft) * b[1234] + ft * b[1235]);
    assert_near(v[c], want + (c == 0 ? U0 : 0), 1e-5);
  }
  /* Beyond the last point: the last point's wind; the record's period wraps t. */
  double w1[3], w2[3];
  wvbi_wind_sample(r, 5000.0, 10.0, w1);
  wvbi_wind_sample(r, 2700.0, 10.0 + (double)N * 0.01, w2);
  for (int c = 0; c < 3; c++) assert_near(w1[c], w2[c], 1e-5);
}

static void test_bad_input(void **state) {
  (void)state;
  wvbi_wind_spec sp = make_spec(20.0);
  wvbi_wind_factors *f = NULL;
  wvbi_error err;
  sp.intensity[1] = 0.0;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, &err), WVBI_EINPUT);
  sp.intensity[1] = 0.08;
  sp.length[2] = -3;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, &err), WVBI_EINPUT);
  sp.length[2] = 30;
  sp.dt = 0;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, &err), WVBI_EINPUT);
  assert_null(f);
  sp.dt = 0.01;
  sp.x[5] = sp.x[4];
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, &err), WVBI_EINPUT);
  sp.x[5] = 50.0;
  /* Offsets must be finite; a failed create leaves *out NULL and the spec as it was. */
  sp.z = calloc(sp.n_points, sizeof *sp.z);
  sp.z[17] = NAN;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, &err), WVBI_EINPUT);
  assert_non_null(strstr(err.msg, "point 17"));
  assert_null(f);
  assert_true(isnan(sp.z[17]) && sp.y == NULL);
  wvbi_wind_spec_free(&sp);
  assert_true(sp.x == NULL && sp.y == NULL && sp.z == NULL && sp.n_points == 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_targets_closed_form),
      cmocka_unit_test(test_targets_dense),
      cmocka_unit_test(test_closed_form_against_dense),
      cmocka_unit_test(test_points_off_the_line),
      cmocka_unit_test(test_reproducible_and_independent),
      cmocka_unit_test(test_still_air_and_close_points),
      cmocka_unit_test(test_sampling),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
