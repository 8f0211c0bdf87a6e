/* Road surfaces against their targets: ISO 8608 PSD (Welch), isotropic
 * coherence gamma^2 between wheel lines, full / none correlation, joints,
 * disk filter, no periodicity, reproducibility and independence of records. */
#include <complex.h>
#include <fftw3.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "test_util.h"
#include "wvbi/pavement.h"

/* A scenario-free spec: one lane at e = -11.3 m with the truck's wheel lines. */
static wvbi_surface_spec spec_for(double gd0, wvbi_pavement_correlation corr) {
  wvbi_surface_spec sp;
  memset(&sp, 0, sizeof sp);
  snprintf(sp.road, sizeof sp.road, "test");
  sp.gd0 = gd0;
  sp.waviness = 2.0;
  sp.n0 = 0.1;
  sp.n1 = 0.01;
  sp.nN = 30.0;
  sp.dr = 0.01;
  sp.correlation = corr;
  sp.x_start = -340.0;
  sp.deck_length = 2643.0;
  sp.x_end = 2983.0;
  sp.joint_length = 1.92;
  sp.seed = 2385;
  sp.n_lines = 2;
  sp.lines = calloc(2, sizeof *sp.lines);
  sp.lines[0] = (wvbi_surface_line){-11.3 + 1.1, 0, 1};
  sp.lines[1] = (wvbi_surface_line){-11.3 - 1.1, 1, 0};
  return sp;
}

/* Welch estimate of cross-spectra of two series over segments of ns points
 * (Hann, 50 % overlap): accumulates S_xx, S_yy, S_xy (one-sided, m^3). */
typedef struct welch {
  size_t ns, nb;
  double *sxx, *syy;
  double complex *sxy;
  size_t nseg;
  double *w, *bx, *by;
  fftw_complex *fx, *fy;
  fftw_plan px, py;
  double dr;
} welch;

static void welch_init(welch *W, size_t ns, double dr) {
  memset(W, 0, sizeof *W);
  W->ns = ns;
  W->nb = ns / 2 + 1;
  W->dr = dr;
  W->sxx = calloc(W->nb, sizeof(double));
  W->syy = calloc(W->nb, sizeof(double));
  W->sxy = calloc(W->nb, sizeof(double complex));
  W->w = malloc(ns * sizeof(double));
  W->bx = fftw_malloc(ns * sizeof(double));
  W->by = fftw_malloc(ns * sizeof(double));
  W->fx = fftw_malloc(W->nb * sizeof(fftw_complex));
  W->fy = fftw_malloc(W->nb * sizeof(fftw_complex));
  W->px = fftw_plan_dft_r2c_1d((int)ns, W->bx, W->fx, FFTW_ESTIMATE);
  W->py = fftw_plan_dft_r2c_1d((int)ns, W->by, W->fy, FFTW_ESTIMATE);
  for (size_t i = 0; i < ns; i++) W->w[i] = 0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)ns);
}

static void welch_add(welch *W, const float *x, const float *y, size_t n) {
  double w2 = 0;
  for (size_t i = 0; i < W->ns; i++) w2 += W->w[i] * W->w[i];
  const double scale = 2.0 * W->dr / w2; /* one-sided density per cycles/m */
  for (size_t s0 = 0; s0 + W->ns <= n; s0 += W->ns / 2) {
    double mx = 0, my = 0;
    for (size_t i = 0; i < W->ns; i++) {
      mx += x[s0 + i];
      my += y[s0 + i];
    }
    mx /= (double)W->ns;
    my /= (double)W->ns;
    for (size_t i = 0; i < W->ns; i++) {
      W->bx[i] = (x[s0 + i] - mx) * W->w[i];
      W->by[i] = (y[s0 + i] - my) * W->w[i];
    }
    fftw_execute(W->px);
    fftw_execute(W->py);
    for (size_t k = 0; k < W->nb; k++) {
      double complex X = W->fx[k], Y = W->fy[k];
      W->sxx[k] += scale * creal(X * conj(X));
      W->syy[k] += scale * creal(Y * conj(Y));
      W->sxy[k] += scale * X * conj(Y);
    }
    W->nseg++;
  }
}

static void welch_free(welch *W) {
  free(W->sxx);
  free(W->syy);
  free(W->sxy);
  free(W->w);
  fftw_free(W->bx);
  fftw_free(W->by);
  fftw_free(W->fx);
  fftw_free(W->fy);
  fftw_destroy_plan(W->px);
  fftw_destroy_plan(W->py);
}

/* The deck part (no joints) of line l. */
static const float *deck_part(const wvbi_surface *s, size_t l, size_t *n) {
  size_t i0 = (size_t)((10.0 - s->x0) / s->dr), i1 = (size_t)((2633.0 - s->x0) / s->dr);
  *n = i1 - i0;
  return s->r + l * s->n_points + i0;
}

static void check_psd(double gd0, const char *road) {
  wvbi_surface_spec sp = spec_for(gd0, WVBI_PAVEMENT_ISOTROPIC);
  snprintf(sp.road, sizeof sp.road, "%s", road);
  welch W;
  welch_init(&W, 16384, sp.dr);
  for (uint64_t rec = 1; rec <= 4; rec++) {
    wvbi_surface *s = NULL;
    assert_int_equal(wvbi_pavement_surface_generate(&sp, rec, &s, NULL), 0);
    size_t n;
    const float *a = deck_part(s, 0, &n), *b = deck_part(s, 1, &n);
    welch_add(&W, a, b, n);
    wvbi_pavement_surface_free(s);
  }
  const double dn = 1.0 / ((double)W.ns * sp.dr);
  /* Octave bands 0.05-0.1, ..., 6.4-12.8 cycles/m; within +-10 % of G_d. */
  double worst = 0;
  for (double lo = 0.05; lo < 10.0; lo *= 2) {
    double est = 0, target = 0;
    for (size_t k = (size_t)ceil(lo / dn); (double)k * dn < 2 * lo; k++) {
      est += 0.5 * (W.sxx[k] + W.syy[k]) / (double)W.nseg;
      target += wvbi_pavement_psd(gd0, 0.1, 2.0, (double)k * dn);
    }
    worst = fmax(worst, fabs(est / target - 1));
    if (fabs(est / target - 1) > 0.10)
      fail_msg("G_d(n0) = %g: band %g-%g cycles/m: PSD %g, target %g (%+.1f %%)", gd0, lo, 2 * lo, est, target,
               100 * (est / target - 1));
  }
  print_message("G_d(n0) = %g m^3: worst octave band %.1f %% off the ISO 8608 PSD\n", gd0, 100 * worst);
  welch_free(&W);
  wvbi_pavement_spec_free(&sp);
}

static void test_psd_class_a(void **state) {
  (void)state;
  check_psd(16e-6, "A");
}
static void test_psd_class_b(void **state) {
  (void)state;
  check_psd(64e-6, "B");
}

/* Magnitude-squared coherence of the two lines 2.2 m apart vs gamma^2, in
 * third-octave bands 0.02-2 cycles/m, averaged over records: within 0.05. */
static void test_coherence(void **state) {
  (void)state;
  const wvbi_pavement_correlation opts[3] = {WVBI_PAVEMENT_ISOTROPIC, WVBI_PAVEMENT_FULL, WVBI_PAVEMENT_UNCORRELATED};
  float *lee_ref = NULL;
  size_t n_ref = 0;
  for (int o = 0; o < 3; o++) {
    wvbi_surface_spec sp = spec_for(16e-6, opts[o]);
    welch W;
    welch_init(&W, 16384, sp.dr);
    for (uint64_t rec = 1; rec <= 4; rec++) {
      wvbi_surface *s = NULL;
      assert_int_equal(wvbi_pavement_surface_generate(&sp, rec, &s, NULL), 0);
      if (rec == 1) {
        /* The reference (leeward) line is the same under every option. */
        if (!lee_ref) {
          n_ref = s->n_points;
          lee_ref = malloc(n_ref * sizeof *lee_ref);
          memcpy(lee_ref, s->r, n_ref * sizeof *lee_ref);
        } else {
          assert_memory_equal(lee_ref, s->r, n_ref * sizeof *lee_ref);
        }
        if (opts[o] == WVBI_PAVEMENT_FULL) assert_memory_equal(s->r, s->r + s->n_points, s->n_points * sizeof(float));
      }
      size_t n;
      const float *a = deck_part(s, 0, &n), *b = deck_part(s, 1, &n);
      welch_add(&W, a, b, n);
      wvbi_pavement_surface_free(s);
    }
    const double dn = 1.0 / ((double)W.ns * sp.dr);
    double worst = 0;
    for (double lo = 0.02; lo < 2.0; lo *= pow(2.0, 1.0 / 3.0)) {
      const double hi = lo * pow(2.0, 1.0 / 3.0);
      double sxx = 0, syy = 0, est, target = 0;
      double complex sxy = 0;
      size_t cnt = 0;
      for (size_t k = (size_t)ceil(lo / dn); (double)k * dn < hi; k++, cnt++) {
        sxx += W.sxx[k];
        syy += W.syy[k];
        sxy += W.sxy[k];
        double g = wvbi_pavement_gamma(2 * M_PI * (double)k * dn * 2.2, 2.0);
        target += opts[o] == WVBI_PAVEMENT_ISOTROPIC ? g * g : opts[o] == WVBI_PAVEMENT_FULL ? 1.0 : 0.0;
      }
      if (!cnt) continue;
      est = creal(sxy * conj(sxy)) / (sxx * syy);
      target /= (double)cnt;
      worst = fmax(worst, fabs(est - target));
      if (fabs(est - target) > 0.05)
        fail_msg("option %d, band %.3f-%.3f: coherence %.3f, target %.3f", o, lo, hi, est, target);
    }
    print_message("correlation option %d: worst coherence error %.3f (0.02-2 cycles/m)\n", o, worst);
    welch_free(&W);
    wvbi_pavement_spec_free(&sp);
  }
  free(lee_ref);
}

static void test_gamma_and_bessel(void **state) {
  (void)state;
  assert_near(wvbi_pavement_gamma(0.0, 2.0), 1.0, 0);
  /* Closed form x K1(x) (A&S polynomials) against the integral K_1. */
  for (double x = 0.013; x < 25; x *= 1.37)
    assert_near(wvbi_pavement_gamma(x, 2.0), x * wvbi_pavement_bessel_k(1.0, x), 3e-7);
  /* K_{1/2}(x) = sqrt(pi / 2x) e^-x: gamma = e^-x for w = 1. */
  for (double x = 0.05; x < 20; x *= 1.9) assert_near(wvbi_pavement_gamma(x, 1.0), exp(-x), 1e-9);
  /* Known value K_0(1) = 0.42102443824070834, K_1(2.5) = 0.07389081634774707 */
  assert_near(wvbi_pavement_bessel_k(0.0, 1.0), 0.42102443824070834, 1e-12);
  assert_near(wvbi_pavement_bessel_k(1.0, 2.5), 0.07389081634774707, 1e-12);
}

static void test_joints(void **state) {
  (void)state;
  wvbi_surface_spec sp = spec_for(64e-6, WVBI_PAVEMENT_ISOTROPIC);
  sp.misalignment = 0.012;
  wvbi_surface *s = NULL;
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 3, &s, NULL), 0);
  size_t flat = 0;
  for (size_t l = 0; l < 2; l++)
    for (size_t i = 0; i < s->n_points; i++) {
      const double x = s->x0 + (double)i * s->dr;
      const float r = s->r[l * s->n_points + i];
      if (fabs(x) <= 0.96 - 1e-9 || fabs(x - 2643.0) <= 0.96 - 1e-9) {
        const float want = (x >= 0 && x <= 2643.0) ? 0.012f : 0.0f;
        assert_true(r == want);
        flat++;
      }
    }
  assert_true(flat >= 2 * 2 * 190);
  /* The deck stands 12 mm above the platforms on average. */
  double mdeck = 0, mplat = 0;
  size_t nd = 0, np = 0;
  for (size_t i = 0; i < s->n_points; i++) {
    const double x = s->x0 + (double)i * s->dr;
    if (x > 5 && x < 2638) {
      mdeck += s->r[i];
      nd++;
    }
    if (x < -5) {
      mplat += s->r[i];
      np++;
    }
  }
  assert_near(mdeck / nd - mplat / np, 0.012, 0.008);
  wvbi_pavement_surface_free(s);
  wvbi_pavement_spec_free(&sp);
}

static void test_disk_filter(void **state) {
  (void)state;
  /* A spike of h on a flat road: the wheel climbs it along its rim,
   * rbar(d) = h + sqrt(R^2 - d^2) - R, for |d| < sqrt(2 R h - h^2). */
  const size_t n = 201;
  const double dr = 0.01, R = 0.3, h = 0.004;
  float r[201] = {0}, f[201];
  r[100] = (float)h;
  wvbi_pavement_disk_filter(r, n, dr, R, f);
  for (size_t i = 0; i < n; i++) {
    const double d = fabs((double)i - 100.0) * dr;
    const double want = fmax(0.0, h + sqrt(fmax(R * R - d * d, 0)) - R);
    assert_near(f[i], want, 1e-7);
  }
  assert_true(f[100 + 4] > 0 && f[100 + 5] == 0.0f); /* sqrt(2Rh - h^2) = 4.9 cm */
  wvbi_pavement_disk_filter(r, n, dr, 0.0, f);
  assert_memory_equal(r, f, sizeof r);

  /* On a random road: r <= rbar <= local max; the PSD is lowered above 1/R. */
  wvbi_surface_spec sp = spec_for(64e-6, WVBI_PAVEMENT_ISOTROPIC);
  sp.n_radii = 1;
  sp.radii[0] = R;
  wvbi_surface *s = NULL;
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 1, &s, NULL), 0);
  const size_t w = (size_t)(R / sp.dr);
  for (size_t i = w; i + w < s->n_points; i += 7) {
    float lmax = -1e9f;
    for (size_t j = i - w; j <= i + w; j++) lmax = fmaxf(lmax, s->r[j]);
    assert_true(s->r_filtered[i] >= s->r[i]);
    assert_true(s->r_filtered[i] <= lmax);
  }
  welch W, F;
  welch_init(&W, 16384, sp.dr);
  welch_init(&F, 16384, sp.dr);
  size_t nn;
  const float *a = deck_part(s, 0, &nn);
  const float *fa = s->r_filtered + (a - s->r);
  welch_add(&W, a, a, nn);
  welch_add(&F, fa, fa, nn);
  const double dn = 1.0 / ((double)W.ns * sp.dr);
  double raw = 0, filt = 0, raw_low = 0, filt_low = 0;
  for (size_t k = (size_t)(1.0 / R / dn); (double)k * dn < 10.0; k++) {
    raw += W.sxx[k];
    filt += F.sxx[k];
  }
  for (size_t k = (size_t)(0.05 / dn); (double)k * dn < 0.1; k++) {
    raw_low += W.sxx[k];
    filt_low += F.sxx[k];
  }
  double raw_hi = 0, filt_hi = 0;
  for (size_t k = (size_t)(10.0 / dn); (double)k * dn < 30.0; k++) {
    raw_hi += W.sxx[k];
    filt_hi += F.sxx[k];
  }
  /* Short waves are bridged, the more the shorter (docs/reference.md §10: the rim
   * follows the profile where its curvature is below 1/R, so on a class B road
   * the effect is a few per cent, as the paper's §5.3 finds). */
  print_message("disk filter R = 0.3 m, road B: PSD ratio %.3f above 1/R, %.3f in 10-30 cycles/m, %.3f at 0.05-0.1\n",
                filt / raw, filt_hi / raw_hi, filt_low / raw_low);
  if (!(filt / raw < 0.99 && filt_hi / raw_hi < filt / raw))
    fail_msg("filtered/raw PSD: %g above 1/R, %g in 10-30 cycles/m", filt / raw, filt_hi / raw_hi);
  assert_near(filt_low / raw_low, 1.0, 0.05); /* long waves pass */
  welch_free(&W);
  welch_free(&F);
  wvbi_pavement_surface_free(s);
  wvbi_pavement_spec_free(&sp);
}

static double correlation(const float *a, const float *b, size_t n, int differenced) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  size_t m = 0;
  for (size_t i = differenced ? 1 : 0; i < n; i++, m++) {
    double x = differenced ? (double)a[i] - a[i - 1] : a[i], y = differenced ? (double)b[i] - b[i - 1] : b[i];
    sa += x;
    sb += y;
    saa += x * x;
    sbb += y * y;
    sab += x * y;
  }
  double ca = saa - sa * sa / m, cb = sbb - sb * sb / m, cab = sab - sa * sb / m;
  return cab / sqrt(ca * cb);
}

static void test_records(void **state) {
  (void)state;
  wvbi_surface_spec sp = spec_for(16e-6, WVBI_PAVEMENT_ISOTROPIC);
  wvbi_surface *a = NULL, *b = NULL, *c = NULL, *a2 = NULL;
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 3, &c, NULL), 0); /* order of generation is irrelevant */
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 1, &a, NULL), 0);
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 2, &b, NULL), 0);
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 1, &a2, NULL), 0);
  const size_t np = a->n_points;
  assert_memory_equal(a->r, a2->r, 2 * np * sizeof(float)); /* same bytes */
  /* Different records are uncorrelated (increments: many degrees of freedom). */
  assert_true(fabs(correlation(a->r, b->r, np, 1)) < 0.02);
  assert_true(fabs(correlation(a->r, c->r, np, 1)) < 0.02);
  /* No periodicity: autocorrelation at 100 m lag (mean over 3 records). */
  const size_t lag = (size_t)(100.0 / sp.dr);
  double ac = 0;
  const wvbi_surface *rec[3] = {a, b, c};
  for (int k = 0; k < 3; k++) ac += correlation(rec[k]->r, rec[k]->r + lag, np - lag, 0) / 3;
  print_message("autocorrelation at 100 m: %.3f; record-to-record correlation of increments %.4f\n", ac,
                correlation(a->r, b->r, np, 1));
  assert_true(fabs(ac) < 0.1);
  /* ... while the paper's grid (dn = 0.01) would repeat exactly: a line of harmonics
   * on that grid correlates to 1 at 100 m. */
  wvbi_pavement_surface_free(a);
  wvbi_pavement_surface_free(b);
  wvbi_pavement_surface_free(c);
  wvbi_pavement_surface_free(a2);
  /* A different seed or road gives a different record. */
  wvbi_surface_spec sp2 = spec_for(16e-6, WVBI_PAVEMENT_ISOTROPIC);
  snprintf(sp2.road, sizeof sp2.road, "other");
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 1, &a, NULL), 0);
  assert_int_equal(wvbi_pavement_surface_generate(&sp2, 1, &b, NULL), 0);
  assert_true(fabs(correlation(a->r, b->r, np, 1)) < 0.02);
  wvbi_pavement_surface_free(a);
  wvbi_pavement_surface_free(b);
  wvbi_pavement_spec_free(&sp);
  wvbi_pavement_spec_free(&sp2);
}

static void test_perfect_and_elevation(void **state) {
  (void)state;
  wvbi_surface_spec sp = spec_for(0.0, WVBI_PAVEMENT_ISOTROPIC);
  sp.misalignment = -0.003;
  wvbi_surface *s = NULL;
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 1, &s, NULL), 0);
  assert_near(wvbi_pavement_surface_elevation(s, 0, -1, -100.0), 0.0, 0);
  assert_near(wvbi_pavement_surface_elevation(s, 1, -1, 1234.567), -0.003, 1e-9);
  assert_near(wvbi_pavement_surface_elevation(s, 1, -1, 5000.0), 0.0, 0); /* beyond the end: constant */
  wvbi_pavement_surface_free(s);
  /* Elevation interpolates linearly between points. */
  sp.gd0 = 16e-6;
  assert_int_equal(wvbi_pavement_surface_generate(&sp, 1, &s, NULL), 0);
  const size_t i = 123456;
  const double x = s->x0 + ((double)i + 0.3) * s->dr;
  assert_near(wvbi_pavement_surface_elevation(s, 0, -1, x), 0.7 * s->r[i] + 0.3 * s->r[i + 1], 1e-9);
  wvbi_pavement_surface_free(s);
  wvbi_pavement_spec_free(&sp);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gamma_and_bessel), cmocka_unit_test(test_psd_class_a),
      cmocka_unit_test(test_psd_class_b),      cmocka_unit_test(test_coherence),
      cmocka_unit_test(test_joints),           cmocka_unit_test(test_disk_filter),
      cmocka_unit_test(test_records),          cmocka_unit_test(test_perfect_and_elevation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
