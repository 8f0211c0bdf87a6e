/* Wind field against its targets: mean and standard deviations per record,
 * von Karman PSD (Welch), exponential coherence at 20 m and 50 m,
 * reproducibility, independence, factor reuse, still air, regularisation,
 * sampling and bad input. */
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
  for (int c = 0; c < 3; c++) { sp.intensity[c] = In[c]; sp.length[c] = Ln[c]; sp.decay[c] = Cn[c]; }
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

static const float *series(const wvbi_wind_record *r, int c, size_t j) { return r->turb + ((size_t)c * r->n_points + j) * r->n_steps; }

/* Per record: mean of u within 2 % of U; sigma (over the record's time and
 * points) within 10 % of I U. */
static void test_mean_and_sigma(void **state) {
  (void)state;
  const double In[3] = {0.11, 0.08, 0.06};
  double worst = 0;
  for (int r = 0; r < NREC; r++) {
    const wvbi_wind_record *rec = recs[r];
    for (int c = 0; c < 3; c++) {
      double s1 = 0, s2 = 0;
      size_t n = 0;
      for (size_t j = 0; j < rec->n_points; j++) {
        const float *f = series(rec, c, j);
        for (size_t i = 0; i < rec->n_steps; i++) { s1 += f[i]; s2 += (double)f[i] * f[i]; n++; }
      }
      const double mean = s1 / n, sigma = sqrt(s2 / n - mean * mean);
      if (c == 0) assert_near(mean + U0, U0, 0.02 * U0);
      worst = fmax(worst, fabs(sigma / (In[c] * U0) - 1));
      if (fabs(sigma / (In[c] * U0) - 1) > 0.10) fail_msg("record %d component %d: sigma %.3f, target %.3f", r + 1, c, sigma, In[c] * U0);
    }
  }
  print_message("worst sigma error over %d records and 3 components: %.1f %%\n", NREC, 100 * worst);
}

/* Welch over segments of 100 s (Hann, 50 % overlap) over all records: octave
 * bands 0.01-1 Hz at 6 far-apart points within 25 % of the von Karman target;
 * co-coherence of every pair of points 20 m apart (on the 10 m grid) and 50 m
 * apart (on the 25 m grid) within 0.1 of exp(-C n dx / U) in bands up to 0.5 Hz. */
static void test_psd_and_coherence(void **state) {
  (void)state;
  const size_t ns = 10000, nb = ns / 2 + 1, M = shared_spec.n_points;
  const double dt = 0.01, df = 1.0 / (ns * dt);
  double *w = malloc(ns * sizeof *w), w2 = 0;
  for (size_t i = 0; i < ns; i++) { w[i] = 0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)ns); w2 += w[i] * w[i]; }
  double *bx = fftw_malloc(ns * sizeof *bx);
  fftw_complex *fx = fftw_malloc(nb * sizeof *fx);
  fftw_plan px = fftw_plan_dft_r2c_1d((int)ns, bx, fx, FFTW_ESTIMATE);
  const size_t kmax = (size_t)(1.3 / df);
  double complex *X = malloc(M * kmax * sizeof *X);
  const double In[3] = {0.11, 0.08, 0.06}, Ln[3] = {108, 54, 30}, Cn[3] = {10, 6.5, 6.5};
  const size_t psd_pts[6] = {3, 30, 50, 70, 90, 110};
  const double sep[2] = {20.0, 50.0};
  for (int c = 0; c < 3; c++) {
    double *S = calloc(kmax, sizeof *S), *Sa = calloc(2 * kmax, sizeof *Sa), *Sb = calloc(2 * kmax, sizeof *Sb);
    double *Sab = calloc(2 * kmax, sizeof *Sab);
    size_t nseg = 0;
    for (int r = 0; r < NREC; r++)
      for (size_t s0 = 0; s0 + ns <= recs[r]->n_steps; s0 += ns / 2) {
        for (size_t j = 0; j < M; j++) {
          const float *f = series(recs[r], c, j) + s0;
          for (size_t i = 0; i < ns; i++) bx[i] = f[i] * w[i];
          fftw_execute(px);
          for (size_t k = 0; k < kmax; k++) X[j * kmax + k] = fx[k];
        }
        for (int p = 0; p < 6; p++)
          for (size_t k = 0; k < kmax; k++) {
            const double complex z = X[psd_pts[p] * kmax + k];
            S[k] += 2 * dt / w2 * creal(z * conj(z));
          }
        for (size_t a = 0; a < M; a++)
          for (size_t b = a + 1; b < M; b++) {
            const double d = shared_spec.x[b] - shared_spec.x[a];
            const int q = fabs(d - 20.0) < 1e-9 && shared_spec.x[b] <= 200 ? 0 : fabs(d - 50.0) < 1e-9 && shared_spec.x[a] >= 225 ? 1 : -1;
            if (q < 0) continue;
            for (size_t k = 0; k < kmax; k++) {
              const double complex za = X[a * kmax + k], zb = X[b * kmax + k];
              Sa[q * kmax + k] += creal(za * conj(za));
              Sb[q * kmax + k] += creal(zb * conj(zb));
              Sab[q * kmax + k] += creal(za * conj(zb));
            }
          }
        nseg += 6;
      }
    double worst_psd = 0, worst_coh = 0;
    for (double lo = 0.01; lo < 1.0; lo *= 2) {
      double est = 0, tgt = 0;
      for (size_t k = (size_t)ceil(lo / df); (double)k * df < 2 * lo; k++) {
        est += S[k] / (double)nseg;
        tgt += wvbi_wind_spectrum(c, (double)k * df, U0, In[c] * U0, Ln[c]);
      }
      worst_psd = fmax(worst_psd, fabs(est / tgt - 1));
      if (fabs(est / tgt - 1) > 0.25) fail_msg("component %d band %g-%g Hz: PSD %g, target %g", c, lo, 2 * lo, est, tgt);
    }
    for (int q = 0; q < 2; q++)
      for (double lo = 0.02; lo < 0.5; lo *= sqrt(2.0)) {
        const double hi = lo * sqrt(2.0);
        double sa = 0, sb = 0, sab = 0, tgt = 0;
        size_t cnt = 0;
        for (size_t k = (size_t)ceil(lo / df); (double)k * df < hi; k++, cnt++) {
          sa += Sa[q * kmax + k];
          sb += Sb[q * kmax + k];
          sab += Sab[q * kmax + k];
          tgt += exp(-Cn[c] * (double)k * df * sep[q] / U0);
        }
        if (!cnt) continue;
        const double coh = sab / sqrt(sa * sb);
        tgt /= (double)cnt;
        worst_coh = fmax(worst_coh, fabs(coh - tgt));
        if (fabs(coh - tgt) > 0.1) fail_msg("component %d, %g m, band %.3f-%.3f Hz: coherence %.3f, target %.3f", c, sep[q], lo, hi, coh, tgt);
      }
    print_message("component %d: worst PSD band error %.1f %%, worst coherence error %.3f\n", c, 100 * worst_psd, worst_coh);
    free(S);
    free(Sa);
    free(Sb);
    free(Sab);
  }
  free(X);
  fftw_destroy_plan(px);
  fftw_free(bx);
  fftw_free(fx);
  free(w);
}

static double corr_increments(const float *a, const float *b, size_t n) {
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 1; i < n; i++) {
    double x = (double)a[i] - a[i - 1], y = (double)b[i] - b[i - 1];
    sab += x * y; saa += x * x; sbb += y * y;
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
  /* Points 1e-300 m apart: an exactly singular coherence matrix (exp(-a dx) = 1), regularised. */
  sp.U = 30.0;
  sp.n_points = 4;
  sp.x[0] = 0.0; sp.x[1] = 1e-300; sp.x[2] = 2e-300; sp.x[3] = 5.0;
  sp.duration = 120;
  assert_int_equal(wvbi_wind_factors_create(&sp, &f, NULL), 0);
  assert_int_equal(wvbi_wind_record_generate(f, 1, &r, NULL), 0);
  for (size_t i = 0; i < 3 * r->n_points * r->n_steps; i++) assert_true(isfinite(r->turb[i]));
  print_message("close points: jitter %g\n", wvbi_wind_factors_jitter(f));
  assert_true(wvbi_wind_factors_jitter(f) > 0 && wvbi_wind_factors_jitter(f) <= 1e-4);
  /* ... and the lines stay (nearly) identical. */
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
  wvbi_wind_spec_free(&sp);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mean_and_sigma),
      cmocka_unit_test(test_psd_and_coherence),
      cmocka_unit_test(test_reproducible_and_independent),
      cmocka_unit_test(test_still_air_and_close_points),
      cmocka_unit_test(test_sampling),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
